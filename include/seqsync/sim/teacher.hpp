// Simulated teachers (thesis 4.2.1: "a finite state machine is used to define the sequence"):
// scripted state machines that activate the scene's MPs in MuJoCo and record labelled
// demonstrations in the core format, at the control rate, with the ground-truth MP labels.
//
// Box picking (thesis 5.2): wam Init, Push, Lift, MoveLeft, LetGo; schunk Init, Lift, MoveLeft,
// LetGo. An MP ends when it has reached its goal (Push: when the box rests against the schunk
// hand); transitions that need no synchronisation get a random delay, Lift, MoveLeft and LetGo
// switch in both arms on the same tick. The box start is jittered a little.
// Simple task (thesis 5.1), standing in for kinesthetic teaching: human-like movements (random
// speeds and pauses, millimetres of goal scatter); in even-numbered demonstrations the left hand
// goes to FrontOfChest first and waits for the right, in odd ones the right goes first; both go to
// AboveHead together (within a tick); the right hand goes Sideways before the left.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/goals.hpp"
#include "seqsync/sim/outcome.hpp"
#include "seqsync/sim/primitive.hpp"
#include "seqsync/sim/scene.hpp"

namespace seqsync::sim {

struct TeacherConfig {
  SceneKind scene = SceneKind::box;
  int demonstrations = 10;
  std::uint64_t seed = 1;
  double control_rate_hz = 100.0;  // also the recording rate
  double box_jitter = 0.015;       // m: uniform jitter of the box start in x and y
  double max_duration = 0.0;       // s: a demonstration longer than this fails (0: 30 box, 20 simple)
};

// Returns "" when valid, otherwise what is wrong.
std::string check(const TeacherConfig& config);

// Deliberate desynchronisation of the box script, for the experiments of thesis figs 5.9/5.11:
// `flow` (0 wam, 1 schunk) starts the MP `lag_mp` this many seconds before the other flow.
struct BoxPerturbation {
  std::string lag_mp;  // "Lift" | "MoveLeft" | "LetGo"; empty: none
  int early_flow = 0;
  double lead = 0.0;  // s
};

struct TeacherRun {
  DemoSet set;                    // demonstrations demo_000.csv, demo_001.csv, ...
  std::vector<Outcome> outcomes;  // per demonstration
};

// Runs the teacher of config.scene. Same config, same set (byte-identical files).
// Throws InputError when the config is invalid.
TeacherRun teach(const TeacherConfig& config);

// One box demonstration with a perturbation, for experiments: the outcome of demonstration `index`
// of `config` (same jitter and delays as teach() would use) when `perturbation` is applied.
Outcome run_box_trial(const TeacherConfig& config, int index, const BoxPerturbation& perturbation);

// The teacher's MPs of every flow (task flow order, in execution order): goals and frames as
// scripted (the simple teacher scatters its goals by a few millimetres around these).
std::vector<std::vector<MovementPrimitive>> scripted_primitives(SceneKind kind);

// The same as the core's goal set (goals[flow][mp], frames "world" or "box"), to compare learned
// goals with the ground truth. The teacher does not write it into its demonstration sets: there,
// goals are for the Segmenter to find.
GoalSet scripted_goals(SceneKind kind);

}  // namespace seqsync::sim
