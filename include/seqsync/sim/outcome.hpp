// Outcomes of a run: whether the scene's task was solved, or when and why it failed. The rules
// are plain functions of per-tick observations (so tests can feed them synthetic trajectories);
// Simulation feeds them every control tick.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

namespace seqsync::sim {

enum class OutcomeStatus : std::uint8_t { pending, success, failure };

// Failure reasons; the identifiers (to_string) are part of the evaluation JSON.
enum class FailureReason : std::uint8_t {
  none,
  dropped_on_floor,  // box: the box touched the floor
  left_on_table,     // box: after being lifted, the box came to rest on the table
  outside_drawer,    // box: the box came to rest somewhere else than inside the drawer
  arm_stuck,         // box: a hand stayed far from its commanded position (blocked)
  timeout,           // the task was not finished within the time limit
  order_violated,    // simple: an order constraint of the demonstrations was broken
  sim_error,         // the simulation stopped on a MuJoCo warning or a bad command
};
const char* to_string(OutcomeStatus s);
const char* to_string(FailureReason r);

struct Outcome {
  OutcomeStatus status = OutcomeStatus::pending;
  FailureReason reason = FailureReason::none;
  double time = 0.0;   // s: when it was decided
  std::string detail;  // human-readable explanation

  bool decided() const { return status != OutcomeStatus::pending; }
  bool success() const { return status == OutcomeStatus::success; }
};

// ---- box picking ----

struct BoxOutcomeConfig {
  double rest_speed = 0.03;         // m/s: the box is at rest below this speed...
  double rest_angular_speed = 0.5;  // rad/s: ...and this angular speed...
  double rest_time = 0.4;           // s: ...for this long
  double lifted_height = 0.05;      // m: the box counts as lifted once this far above its start
  double stuck_error = 0.08;        // m: a hand this far from its commanded position...
  double stuck_time = 1.0;          // s: ...for this long is stuck
};

// What the box rules look at, every control tick.
struct BoxObservation {
  double t = 0.0;
  Eigen::Vector3d box = Eigen::Vector3d::Zero();               // box centre (world, m)
  double speed = 0.0;                                          // m/s
  double angular_speed = 0.0;                                  // rad/s
  bool on_floor = false, on_table = false, on_drawer = false;  // box contacts
  bool held = false;                                           // the box touches a hand
  std::array<double, 2> tracking_error{0.0, 0.0};              // m: |commanded - measured| hand position per arm
};

class BoxOutcomeRules {
 public:
  BoxOutcomeRules() = default;
  // start: the box's start centre; drawer_min/max: the drawer's inner volume (world, m).
  // arm_names: the flows' names, for the detail text.
  BoxOutcomeRules(const BoxOutcomeConfig& config, const Eigen::Vector3d& start, const Eigen::Vector3d& drawer_min,
                  const Eigen::Vector3d& drawer_max, double timeout,
                  const std::array<std::string, 2>& arm_names = {"first", "second"});
  // Feeds one tick; returns the outcome so far (latched once decided). Allocation-free unless
  // it decides (the detail text).
  const Outcome& observe(const BoxObservation& o);
  const Outcome& outcome() const { return outcome_; }

 private:
  void decide(OutcomeStatus s, FailureReason r, double t, std::string detail);
  BoxOutcomeConfig config_;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero(), drawer_min_ = Eigen::Vector3d::Zero(),
                  drawer_max_ = Eigen::Vector3d::Zero();
  double timeout_ = 60.0;
  std::array<std::string, 2> arm_names_{"first", "second"};
  bool lifted_ = false;
  double rest_since_ = -1.0;
  std::array<double, 2> stuck_since_{-1.0, -1.0};
  Outcome outcome_;
};

// ---- simple task ----

// The simple task's MPs in their demonstrated order.
enum class SimpleMp : std::uint8_t { Init, FrontOfChest, AboveHead, Sideways, other };
SimpleMp simple_mp(const std::string& name);

struct SimpleOutcomeConfig {
  double sync_tolerance = 0.3;    // s: AboveHead must start in both hands within this
  double reach_tolerance = 0.03;  // m: a hand has reached its MP's goal when this close
};

struct SimpleObservation {
  double t = 0.0;
  std::array<SimpleMp, 2> mp{SimpleMp::Init, SimpleMp::Init};  // active MP per flow (left, right)
  std::array<bool, 2> reached{false, false};                   // hand at its MP's goal
};

// Order constraints of the demonstrations (thesis 5.1): MPs in order Init, FrontOfChest, AboveHead,
// Sideways in each hand; no hand starts AboveHead before the other has reached FrontOfChest; both
// start AboveHead within sync_tolerance; the right hand starts Sideways before the left. Success
// when both hands have reached Sideways.
class SimpleOutcomeRules {
 public:
  SimpleOutcomeRules() = default;
  SimpleOutcomeRules(const SimpleOutcomeConfig& config, double timeout);
  const Outcome& observe(const SimpleObservation& o);
  const Outcome& outcome() const { return outcome_; }

 private:
  void violate(double t, std::string detail);
  SimpleOutcomeConfig config_;
  double timeout_ = 60.0;
  std::array<SimpleMp, 2> last_{SimpleMp::Init, SimpleMp::Init};
  std::array<bool, 2> chest_reached_{false, false};
  std::array<double, 2> above_at_{-1.0, -1.0};
  std::array<double, 2> sideways_at_{-1.0, -1.0};
  Outcome outcome_;
};

}  // namespace seqsync::sim
