// Conditions of a scene file: the teacher's switch conditions, the outcome rules and the judge's
// ground truth are all written in this small language (docs/formats.md, "Conditions"), read once
// into a flat table and evaluated every control tick without allocating.
#pragma once

#include <cstdint>
#include <vector>

namespace seqsync::sim {

class Simulation;

enum class ConditionKind : std::uint8_t {
  always,          // true
  all,             // every child holds
  any,             // some child holds
  negation,        // its child does not hold ("not")
  ever,            // its child has held at some tick of this run (latched)
  active,          // flow `flow` runs MP `mp`
  started,         // flow `flow` has started MP `mp` in this run
  reached,         // flow `flow` runs MP `mp` and has reached its goal (see Condition::measure_hand)
  contact,         // a geom of group `a` touches a geom of group `b`
  object_speed,    // object `object` moves slower than `value` m/s (and than `value2` rad/s when > 0)
  inside,          // object `object`'s position is inside region `region`
  object_above,    // object z > value (+ its start z when from_start)
  object_below,    // object z < value (+ its start z when from_start)
  tracking_error,  // a hand (flow `flow`, or any when -1) is more than `value` m from its commanded position
  started_apart,   // flows `flow` and `flow2` started MPs `mp` and `mp2` more than `value` s apart
  order_broken,    // a flow (`flow`, or any when -1) left the teacher's MP order
};

// One node of a scene's condition table. Children are indices into the same table.
struct Condition {
  ConditionKind kind = ConditionKind::always;
  std::vector<int> children;
  int flow = -1, mp = -1, flow2 = -1, mp2 = -1;
  int a = -1, b = -1;  // geom groups
  int object = -1, region = -1;
  double value = 0.0, value2 = 0.0;
  double tolerance = 0.003;   // reached: m
  double hand_speed = -1.0;   // reached: m/s bound on the hand's speed (< 0: not checked)
  bool measure_hand = false;  // reached: the hand (not the MP's reference) is within tolerance of the goal
  bool from_start = false;    // object_above/below: relative to the object's start height
  double hold = 0.0;          // s: the condition holds only after holding this long without a break
};

// What a condition is evaluated on, besides the simulation's physical state.
struct ConditionInputs {
  const Simulation* sim = nullptr;  // needed by the physical kinds only
  int flows = 0;                    // number of flows
  // Per flow: the index of the MP it runs among its scene MPs (-1: none, or one the scene lacks).
  const int* active = nullptr;
  // started[flow][mp] (flattened with stride max_mps): the time (s) the flow started the MP, < 0 if not.
  const double* started = nullptr;
  int max_mps = 0;
  // Per flow: whether it has left the teacher's MP order (order_broken).
  const char* order_broken = nullptr;
  double t = 0.0;  // s
  // The judge's view: `reached` is measured on the hand with the scene's judge tolerances.
  bool judge = false;
  double judge_tolerance = 0.02, judge_speed = 0.1;
};

// The run-time state of a condition table (hold timers, ever latches): one per evaluator.
class ConditionState {
 public:
  ConditionState() = default;
  explicit ConditionState(const std::vector<Condition>& table) { reset(table); }
  void reset(const std::vector<Condition>& table);
  // Evaluates node `root` (-1: always true) at inputs.t. Every node of its subtree is evaluated
  // (no short cut), so hold timers and latches see every tick. Allocation-free.
  bool evaluate(const std::vector<Condition>& table, int root, const ConditionInputs& in);

 private:
  bool node(const std::vector<Condition>& table, int i, const ConditionInputs& in);
  std::vector<double> since_;  // per node: when its raw value became true (< 0: false)
  std::vector<char> latched_;  // per node: ever true
};

}  // namespace seqsync::sim
