// A scene's ground truth, to judge a reproduction by (thesis 3.1's error cases): the MP order of
// every flow, the synchronisation points the teacher demonstrates, and the conditions the teacher
// switches on, all derived from the scene file (sim::SceneSpec).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "seqsync/learn/skill_model.hpp"
#include "seqsync/sim/simulation.hpp"

namespace seqsync::eval {

using sim::TruthTransition;

struct GroundTruth {
  std::vector<std::string> flows;               // flow names, task order
  std::vector<std::vector<std::string>> order;  // per flow: its MPs in execution order
  // The demonstrated synchronisation points (box: Lift, MoveLeft, LetGo; simple: AboveHead).
  std::vector<std::pair<TruthTransition, TruthTransition>> sync_points;
};

GroundTruth ground_truth(const sim::SceneSpec& scene);

// For every model node, the index of the ground-truth MP it stands for (-1: none). Nodes named like
// the scene's MPs map by name; generated names (a segmented set's `<flow>_mp<k>`) map by their
// position along the model's most frequent path from the initial node.
std::vector<std::vector<int>> map_to_truth(const SkillModel& model, const GroundTruth& truth);

// The thesis's error cases (3.1), counted over one run.
struct ErrorCases {
  int early = 0;             // a flow switched before the teacher's condition for it held
  int late = 0;              // the condition held more than 1 s (or to the end) without a switch
  int wrong_successor = 0;   // a flow switched to another MP than the demonstrated successor
  int async_sync_point = 0;  // the members of a ground-truth SP switched on different ticks
  int stuck = 0;             // a flow stayed in an MP to the end because another moved on too early
  ErrorCases& operator+=(const ErrorCases& o);
};

// Judges a run tick by tick: feed every tick's active MPs (after the executor's decision) and the
// simulation state; finish() at the end.
// The condition for leaving an MP is the teacher's for entering its successor (any variant), a
// follower's `started` expanded into its leader's condition, measured with the scene's judge
// tolerances (sim::SceneSpec::switch_conditions).
class ErrorJudge {
 public:
  ErrorJudge(const sim::SceneSpec& scene, std::vector<std::vector<int>> node_to_truth, double control_period);
  // nodes[c]: the model node flow c runs at this tick (-1 before its start).
  void observe(long tick, const sim::Simulation& sim, const std::vector<int>& nodes);
  void finish(bool success);
  const ErrorCases& cases() const { return cases_; }
  // One line per counted error case ("2.31 s wam: early Push -> Lift"), in order.
  const std::vector<std::string>& notes() const { return notes_; }
  // Per ground-truth SP: |tick difference| of its members' switches, nullopt if one never switched.
  std::vector<std::optional<long>> sync_gaps() const;

 private:
  bool switch_condition(const sim::Simulation& sim, int flow, double t);
  const sim::SceneSpec& scene_;
  GroundTruth truth_;
  sim::ConditionState state_;
  std::vector<int> active_mp_;   // per flow: the scene MP index of active_ (-1: none)
  std::vector<double> started_;  // per flow and scene MP: when the judge saw it entered (s; < 0: not)
  int max_mps_ = 1;
  std::vector<std::vector<int>> node_to_truth_;
  double period_;
  std::vector<int> node_, active_;  // per flow: model node, truth MP index
  std::vector<long> held_since_;    // per flow: tick the switch condition first held, -1
  std::vector<bool> held_ever_, late_counted_;
  std::vector<bool> early_switch_;              // per flow: it made an early switch
  std::vector<std::vector<long>> switch_tick_;  // per flow, per truth MP index: tick it was entered
  ErrorCases cases_;
  std::vector<std::string> notes_;
  std::vector<double> entered_at_;  // per flow
  void note(long tick, int flow, const std::string& what);
};

}  // namespace seqsync::eval
