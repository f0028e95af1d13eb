// The Executor: in real time, from the robot state, decides which MP each flow runs.
// Like MuJoCo's mj_step(const mjModel*, mjData*): the learned SkillModel is immutable, the
// ExecutorState holds everything that changes, preallocated, so step() never allocates.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "seqsync/learn/decision.hpp"
#include "seqsync/learn/skill_model.hpp"

namespace seqsync {

enum class FlowStatus : std::uint8_t {
  not_started,  // before its start time: no active MP
  running,      // executing its active MP
  waiting,      // its classifier chose a sync-group transition and waits for the partners, or a
                // transition with an order constraint and waits for the other flow's earlier one
  rejected,     // this tick's input was rejected; the MP is held
  stalled,      // at a sync group (in the MP before one of its transitions) for longer than the
                // model's stall_after: the group is not coming (a partner blocked, lost). The flow
                // goes on as before; the group still switches only whole
};
const char* to_string(FlowStatus s);

// Result of one step.
enum class StepResult : std::uint8_t {
  ok,
  input_rejected,       // a non-finite feature or time: every flow keeps its MP
  wrong_size,           // the feature vector does not have the model's size: nothing changed
  time_not_increasing,  // t is not after the previous step's t: nothing changed
};
const char* to_string(StepResult r);

struct FlowState {
  int node = -1;  // active node (MP id), -1 before the start
  FlowStatus status = FlowStatus::not_started;
  double start_time = 0.0;    // when the flow starts
  double entered_at = 0.0;    // when the active node became active
  double time_in_node = 0.0;  // t - entered_at at the last step
  int pending = -1;           // successor latched while waiting (sync group, order constraint), else -1
  int previous = -1;          // the node before the last switch, -1 before the first
  bool switched = false;      // the flow changed node (or started) in the last step
  int decided = kStay;        // the classifier's class in the last step (internal)
};

// Everything the executor changes while running, sized once for a model.
struct ExecutorState {
  std::vector<FlowState> flows;
  // counts[c](from, to): how often flow c took edge from -> to since reset (occurrence index - 1).
  std::vector<Eigen::MatrixXi> counts;
  // Gate table: one entry per gated member transition, with its group.
  struct GateEntry {
    TransitionId id;
    int group;
  };
  std::vector<GateEntry> gates;
  std::vector<std::uint8_t> group_gated;  // per group: 1 when it has gated members (fixed)
  std::vector<std::uint8_t> group_votes;  // per group: scratch for this tick
  std::vector<std::uint8_t> group_flows;  // [group * flows + flow]: 1 when the flow has gated members (fixed)
  std::vector<std::uint8_t> flow_ready;   // [group * flows + flow]: scratch for this tick
  std::vector<int> fired_groups;          // groups that fired in the last step (first num_fired)
  // before_group[c][node]: 1 when the node is the `from` of a sync-group transition of flow c
  // (fixed; where a flow can become `stalled`).
  std::vector<std::vector<std::uint8_t>> before_group;
  // Per order constraint of the model: when its `before` transition first happened in this run,
  // NaN until then.
  std::vector<double> order_since;
  int num_fired = 0;
  int combination = -1;  // combination approach: the active combination node
  int phase = -1;        // hierarchical approach: the active phase, -1 before the first flow starts
  DecisionScratch scratch;
  double last_t = 0.0;
  bool has_last_t = false;

  // Sizes everything for `model` and resets with every flow starting at time 0.
  explicit ExecutorState(const SkillModel& model);
  ExecutorState() = default;
};

// Restarts execution: flow c starts at start_times[c] (absolute time, same clock as step's t);
// missing entries start at 0. The combination approach cannot start flows independently: all
// start together at the earliest start time (its higher level switches all flows at once). The
// hierarchical approach starts each flow at its own time, in the entry MP of the phase active
// then. Allocates nothing when the state was built for this model.
void reset(const SkillModel& model, ExecutorState& state, const std::vector<double>& start_times = {});

// One control tick. features: `size` values in the model's feature order (model.task.features).
// Starts the flows whose start time has come, evaluates the classifier of every running flow
// (hierarchical: the phase's first, then, while the phase stays, the flows' within the phase),
// switches the flows that decide to, and switches the members of a sync group together on one
// tick (when the model's joint gate is on). A flow that chooses the `after` transition of an order
// constraint waits until the `before` transition happened at least min_lag earlier. No heap
// allocation, bounded time, never throws.
StepResult step(const SkillModel& model, ExecutorState& state, double t, const double* features, int size);

// Whether, in the last step, a sync group of the model switched with a member missing: some member
// flow took its member transition while another member flow took none of its own. Never true when
// the joint gate is on (reproduce counts it in every run; fuzz_replay checks it).
bool group_switched_incomplete(const SkillModel& model, const ExecutorState& state);

}  // namespace seqsync
