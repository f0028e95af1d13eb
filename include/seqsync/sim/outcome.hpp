// Outcomes of a run: whether the scene's task was solved, or when and why it failed. The rules
// are the scene file's (SceneSpec::outcome), evaluated by Simulation every control tick; two
// reasons are seqsync's own: `timeout` and `sim_error`.
#pragma once

#include <cstdint>
#include <string>

namespace seqsync::sim {

enum class OutcomeStatus : std::uint8_t { pending, success, failure };
const char* to_string(OutcomeStatus s);

// Failure reasons every scene has; the others are named by its outcome rules.
inline constexpr const char* kTimeout = "timeout";     // the task was not finished within the time limit
inline constexpr const char* kSimError = "sim_error";  // the simulation stopped on a MuJoCo warning or a bad command

struct Outcome {
  OutcomeStatus status = OutcomeStatus::pending;
  std::string reason;  // failure reason identifier (part of the evaluation JSON); "" unless failed
  double time = 0.0;   // s: when it was decided
  std::string detail;  // human-readable explanation

  bool decided() const { return status != OutcomeStatus::pending; }
  bool success() const { return status == OutcomeStatus::success; }
};

}  // namespace seqsync::sim
