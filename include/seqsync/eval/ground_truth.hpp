// The scenes' own ground truth, to judge a reproduction by (thesis 3.1's error cases): the MP
// order of every flow, the synchronisation points the teacher demonstrates, and the conditions the
// teacher uses to switch (an MP has reached its goal; for Push, the box rests on the schunk hand).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "seqsync/learn/skill_model.hpp"
#include "seqsync/sim/simulation.hpp"

namespace seqsync::eval {

// A ground-truth transition: flow c switches from order[c][from] to order[c][from + 1].
struct TruthTransition {
  int flow = 0;
  int from = 0;  // index into GroundTruth::order[flow]
};

struct GroundTruth {
  sim::SceneKind scene = sim::SceneKind::box;
  std::vector<std::string> flows;               // flow names, task order
  std::vector<std::vector<std::string>> order;  // per flow: its MPs in execution order
  // The demonstrated synchronisation points (box: Lift, MoveLeft, LetGo; simple: AboveHead).
  std::vector<std::pair<TruthTransition, TruthTransition>> sync_points;
};

const GroundTruth& ground_truth(sim::SceneKind scene);

// For every model node, the index of the ground-truth MP it stands for (-1: none). Nodes named like
// the scene's MPs map by name; generated names (a segmented set's `<flow>_mp<k>`) map by their
// position along the model's most frequent path from the initial node.
std::vector<std::vector<int>> map_to_truth(const SkillModel& model, const GroundTruth& truth);

// Whether the teacher's condition for leaving MP order[flow][from] holds in the simulation now.
// active[c]: the ground-truth MP index each flow runs now (-1 before its start).
bool switch_condition(const GroundTruth& truth, const sim::Simulation& sim, const std::vector<int>& active,
                      int flow);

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
class ErrorJudge {
 public:
  ErrorJudge(const GroundTruth& truth, std::vector<std::vector<int>> node_to_truth, double control_period);
  // nodes[c]: the model node flow c runs at this tick (-1 before its start).
  void observe(long tick, const sim::Simulation& sim, const std::vector<int>& nodes);
  void finish(bool success);
  const ErrorCases& cases() const { return cases_; }
  // One line per counted error case ("2.31 s wam: early Push -> Lift"), in order.
  const std::vector<std::string>& notes() const { return notes_; }
  // Per ground-truth SP: |tick difference| of its members' switches, nullopt if one never switched.
  std::vector<std::optional<long>> sync_gaps() const;

 private:
  const GroundTruth& truth_;
  std::vector<std::vector<int>> node_to_truth_;
  double period_;
  std::vector<int> node_, active_;           // per flow: model node, truth MP index
  std::vector<long> held_since_;             // per flow: tick the switch condition first held, -1
  std::vector<bool> held_ever_, late_counted_;
  std::vector<bool> early_switch_;           // per flow: it made an early switch
  std::vector<std::vector<long>> switch_tick_;  // per flow, per truth MP index: tick it was entered
  ErrorCases cases_;
  std::vector<std::string> notes_;
  std::vector<double> entered_at_;   // per flow
  void note(long tick, int flow, const std::string& what);
};

}  // namespace seqsync::eval
