// Closed-loop reproduction (thesis 5.1.3, 5.2.3): each control tick the scene's features go to the
// executor, and the MPs it activates drive the arms. The run is judged against the scene's ground
// truth: outcome, switches, synchronisation gaps and the thesis's error cases.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "seqsync/eval/ground_truth.hpp"
#include "seqsync/execute/executor.hpp"
#include "seqsync/sim/simulation.hpp"

namespace seqsync::eval {

// A fault injected in closed loop (`reproduce --fault`, `eval --fault`; docs/evaluation.md,
// "Faults"). Times are simulated seconds from the run's start.
struct Fault {
  enum class Kind : std::uint8_t {
    block,   // flow's arm held still for `seconds` from `at` (Simulation::set_held; MPs still switch)
    freeze,  // `feature` keeps the value it had at `at` for `ticks` ticks
    drop,    // `feature` reads NaN for `ticks` ticks from `at`
    nan,     // every feature reads NaN for `ticks` ticks from `at`
    delay,   // flow starts `seconds` (at most kMaxFaultDelay) later
    knock,   // the scene's first object gets `velocity` at `at`
  };
  Kind kind = Kind::block;
  int flow = -1;
  int feature = -1;
  double at = 0.0;
  double seconds = 0.0;
  int ticks = 0;
  Eigen::Vector3d velocity = Eigen::Vector3d(0.0, 1.5, 0.5);
  std::string text;  // as given
};
inline constexpr double kMaxFaultDelay = 10.0;
// Parses "block:FLOW:AT:SECONDS", "freeze:FEATURE:AT:TICKS", "drop:FEATURE:AT:TICKS",
// "nan:AT:TICKS", "delay:FLOW:SECONDS" or "knock:AT[:VX,VY,VZ]" against `task`. Throws
// ConfigError naming the fault and what is wrong.
Fault parse_fault(const std::string& text, const Task& task);

struct ReproduceConfig {
  std::vector<double> start_offsets;  // s, per flow (missing: 0); the hierarchical approach ignores them
  double noise = 0.0;                 // m: Gaussian noise on the position features the executor sees
  std::uint64_t seed = 1;             // of the noise
  // Robustness experiments: from this time (s) on, feature `nan_feature` reads NaN (-1: never).
  double nan_from = -1.0;
  int nan_feature = 0;
  // Knock the scene's first object away at this time (s; -1: never) with this velocity (m/s).
  double knock_at = -1.0;
  Eigen::Vector3d knock_velocity = Eigen::Vector3d(0.0, 1.5, 0.5);
  // Called after every tick on which a flow switched (not for starts), with the simulation and a
  // description ("wam: Push -> Lift"), e.g. to take pictures.
  using SwitchCallback = std::function<void(const sim::Simulation&, const std::string&)>;
  SwitchCallback on_switch;
  std::vector<Fault> faults;
  // Record every tick's switch score of each flow's active classifier (ReproduceRun::switch_scores),
  // computed beside the executor's step, not in it.
  bool record_switch_scores = false;
  // Record MuJoCo's controls of every tick (ReproduceRun::controls): what the physics alone needs
  // to run the same motion again (sim/bare_physics.hpp, `seqsync bench`'s sim_vs_bare_mujoco).
  bool record_controls = false;
};

std::string check(const ReproduceConfig& config, const SkillModel& model);

struct SwitchRecord {
  int flow = 0;
  int from = -1;  // model node; -1 for the start
  int to = 0;
  double time = 0.0;
  long tick = 0;
};

// A sync group of the model that fired (its member flows switched together): the executor's
// fired_groups of one tick.
struct SyncEvent {
  int group = 0;  // index into the model's sync_groups
  long tick = 0;
  double time = 0.0;
};

struct ReproduceRun {
  sim::Outcome outcome;
  double duration = 0.0;  // s simulated
  long ticks = 0;
  std::vector<SwitchRecord> switches;  // starts included (from = -1)
  // Activations: per tick, its time and the node of every flow (-1 before its start).
  std::vector<double> t;
  std::vector<std::vector<int>> nodes;  // nodes[c][tick]
  Demonstration features;               // true features per tick, labelled with the active MPs
  // MuJoCo's qpos per tick, at the times t (nq x ticks): the scene's poses for a replay (seqsync view).
  Eigen::MatrixXd qpos;
  std::vector<SyncEvent> sync_events;  // in tick order
  ErrorCases error_cases;
  std::vector<std::string> error_notes;        // what each counted error case was
  std::vector<std::optional<long>> sync_gaps;  // per ground-truth SP
  int rejected_steps = 0;                      // ticks whose input the executor rejected (non-finite)
  // Ticks on which a member of one of the model's sync groups switched along its member transition
  // while another member flow did not switch along one of its own: a group that switched with a
  // member missing. 0 whenever the joint gate is on.
  int sync_group_violations = 0;
  // Per flow: the first time its status was `stalled` (NaN: never), and since when it had been in
  // its MP then.
  std::vector<double> stalled_at, stalled_since;
  // With ReproduceConfig::record_switch_scores: switch_scores[c][tick], learn/switch_score.hpp's
  // score of the classifier of the node flow c ran at the tick's start, on the features the
  // executor saw (NaN before the flow's start, or when the node has no classifier of its own:
  // terminal, as every flow node of the hierarchical and combination approaches). Else empty.
  std::vector<std::vector<double>> switch_scores;
  // With ReproduceConfig::record_controls: MuJoCo's ctrl of every completed tick (nu x ticks), as
  // the control layer set it for the tick's physics steps. Else empty.
  Eigen::MatrixXd controls;
};

// Runs `model` in `sim` (reset first) until the outcome is decided or the simulation's timeout.
// The model's features must be the scene's (throws ConfigError otherwise). Never throws on bad
// simulation states: a MuJoCo warning ends the run with outcome sim_error.
ReproduceRun reproduce(const SkillModel& model, sim::Simulation& sim, const ReproduceConfig& config);

// The failure reason identifier of a run ("" on success): the simulation's (dropped_on_floor, ...),
// or invalid_input when the run did not finish and the executor had rejected non-finite input.
std::string failure_reason(const ReproduceRun& run);

// The MP a model node stands for in the simulation (goal and frame from the model): the goal's
// first three values are the hand position; a fourth, the grip command, closes the gripper from 0.5.
sim::MovementPrimitive primitive_of(const SkillModel& model, int flow, int node);

}  // namespace seqsync::eval
