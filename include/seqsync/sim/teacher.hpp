// Simulated teachers (thesis 4.2.1: "a finite state machine is used to define the sequence"): the
// scene file's scripted teacher activates the scene's MPs in MuJoCo and records labelled
// demonstrations in the core format, at the control rate, with the ground-truth MP labels.
//
// Per flow the script is a list of steps: activate an MP once a condition has held for a random
// wait (goal reached, another flow's MP reached or started, a contact made, an object at rest).
// Demonstration m follows variant m % variants; waits, object start jitter and the human-like
// scatter of goals and speeds are drawn from the seed, one stream per demonstration.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/sim/outcome.hpp"
#include "seqsync/sim/scene.hpp"

namespace seqsync::sim {

// scripted: every step fires when its condition has held for its wait, so steps that follow
// another flow's start switch on the same tick. human: each step after a flow's first fires a
// random reaction time later (the scene file's teacher.reaction), drawn per flow, so transitions
// that belong together differ by tens of milliseconds, as a human demonstrator's do.
enum class TeacherKind { scripted, human };

const char* to_string(TeacherKind kind);
bool parse_teacher_kind(const std::string& name, TeacherKind& kind);  // "scripted" | "human"

struct TeacherConfig {
  std::shared_ptr<const SceneModel> scene;  // required
  TeacherKind kind = TeacherKind::scripted;
  int demonstrations = 10;
  std::uint64_t seed = 1;
  double control_rate_hz = 100.0;  // also the recording rate
  double max_duration = 0.0;       // s: a demonstration longer than this fails (0: the scene's)
  // Also record MuJoCo's qpos at every sample (TeacherRun::qpos), for 3D replays (seqsync view).
  bool record_qpos = false;
};

// Returns "" when valid, otherwise what is wrong.
std::string check(const TeacherConfig& config);
// The memory the demonstrations of teach(config) need at most (recording_bytes: every
// demonstration as long as the scene's max duration), for a check against a cap before teaching.
std::uint64_t teaching_bytes(const TeacherConfig& config);

// Deliberate desynchronisation, for the experiments of thesis figs 5.9/5.11: every flow but
// `early_flow` starts the MP named `mp` this many seconds after its script says so.
struct Perturbation {
  std::string mp;  // an MP more than one flow runs; empty: none
  int early_flow = 0;
  double lead = 0.0;  // s
};

struct TeacherRun {
  DemoSet set;                    // demonstrations demo_01.csv, demo_02.csv, ... (demo_file_name)
  std::vector<Outcome> outcomes;  // per demonstration
  // With record_qpos, per demonstration MuJoCo's qpos at its samples (nq x samples); else empty.
  std::vector<Eigen::MatrixXd> qpos;
};

// Runs the scene's teacher. Same config, same set (byte-identical files).
// Throws ConfigError when the config is invalid.
TeacherRun teach(const TeacherConfig& config);

// The outcome of demonstration `index` of `config` (same waits and jitter as teach() would use)
// when `perturbation` is applied. Throws ConfigError for a perturbation the scene cannot have.
Outcome run_trial(const TeacherConfig& config, int index, const Perturbation& perturbation);

}  // namespace seqsync::sim
