// The real-time executor. Decisions of all flows are taken first, then applied, so no flow sees
// another flow's switch of the same tick.
#include "seqsync/execute/executor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace seqsync {

const char* to_string(FlowStatus s) {
  switch (s) {
    case FlowStatus::not_started:
      return "not_started";
    case FlowStatus::running:
      return "running";
    case FlowStatus::waiting:
      return "waiting";
    case FlowStatus::stalled:
      return "stalled";
    case FlowStatus::rejected:
      return "rejected";
  }
  return "?";
}

const char* to_string(StepResult r) {
  switch (r) {
    case StepResult::ok:
      return "ok";
    case StepResult::input_rejected:
      return "input_rejected";
    case StepResult::wrong_size:
      return "wrong_size";
    case StepResult::time_not_increasing:
      return "time_not_increasing";
  }
  return "?";
}

ExecutorState::ExecutorState(const SkillModel& model) {
  flows.resize(model.flows.size());
  for (const ModelFlow& f : model.flows) {
    const auto n = static_cast<Eigen::Index>(f.nodes.size());
    counts.push_back(Eigen::MatrixXi::Zero(n, n));
    for (const ModelNode& node : f.nodes)
      if (is_trained(node.classifier.kind)) scratch.reserve(node.classifier);
  }
  for (const CombinationNode& h : model.combinations)
    if (is_trained(h.classifier.kind)) scratch.reserve(h.classifier);
  for (const PhaseNode& p : model.phases) {
    if (is_trained(p.classifier.kind)) scratch.reserve(p.classifier);
    for (const PhaseFlow& f : p.flows)
      for (const PhaseMp& m : f.mps)
        if (is_trained(m.classifier.kind)) scratch.reserve(m.classifier);
  }
  // Flow starts cannot be gated: a flow's start is set by reset(), not by a classifier.
  if (model.joint_gate) {
    for (size_t g = 0; g < model.sync_groups.size(); ++g)
      for (const TransitionId& id : model.sync_groups[g])
        if (!id.is_start()) gates.push_back({id, static_cast<int>(g)});
  }
  before_group.resize(model.flows.size());
  for (size_t c = 0; c < model.flows.size(); ++c) before_group[c].assign(model.flows[c].nodes.size(), 0);
  for (const auto& group : model.sync_groups)
    for (const TransitionId& id : group)
      if (!id.is_start()) before_group[static_cast<size_t>(id.flow)][static_cast<size_t>(id.from)] = 1;
  group_gated.assign(model.sync_groups.size(), 0);
  const size_t F = model.flows.size();
  group_flows.assign(model.sync_groups.size() * F, 0);
  flow_ready.assign(std::max(model.sync_groups.size(), size_t{1}) * F, 0);
  for (const auto& e : gates) {
    group_gated[e.group] = 1;
    group_flows[static_cast<size_t>(e.group) * F + static_cast<size_t>(e.id.flow)] = 1;
  }
  group_votes.resize(model.sync_groups.size());
  fired_groups.resize(model.sync_groups.size());
  order_since.resize(model.order_constraints.size());
  reset(model, *this);
}

void reset(const SkillModel& model, ExecutorState& state, const std::vector<double>& start_times) {
  for (size_t c = 0; c < state.flows.size(); ++c) {
    FlowState& f = state.flows[c];
    f = FlowState{};
    f.start_time = c < start_times.size() ? start_times[c] : 0.0;
    state.counts[c].setZero();
  }
  // A change of combination may switch several flows at once, so a combination model knows no
  // state with one flow started and another not: all start together at the earliest time.
  if (model.approach == Approach::combination) {
    double earliest = state.flows.empty() ? 0.0 : state.flows[0].start_time;
    for (const FlowState& f : state.flows) earliest = std::min(earliest, f.start_time);
    for (FlowState& f : state.flows) f.start_time = earliest;
  }
  std::fill(state.order_since.begin(), state.order_since.end(), std::numeric_limits<double>::quiet_NaN());
  state.combination = -1;
  state.phase = -1;
  state.num_fired = 0;
  state.has_last_t = false;
}

namespace {

// The sync group gating edge from -> to of flow c (at every occurrence), or -1.
int gate_of(const ExecutorState& state, int c, int from, int to) {
  for (const auto& e : state.gates) {
    if (e.id.flow == c && e.id.from == from && e.id.to == to) return e.group;
  }
  return -1;
}

// Whether flow c must not take edge from -> to at time t yet: an order constraint puts it after a
// transition of another flow that has not happened, or happened less than min_lag ago.
bool order_blocked(const SkillModel& model, const ExecutorState& state, int c, int from, int to, double t) {
  constexpr double kTickSlack = 1e-9;  // a lag of exactly min_lag is enough
  for (size_t k = 0; k < model.order_constraints.size(); ++k) {
    const TransitionId& after = model.order_constraints[k].after;
    if (after.flow != c || after.from != from || after.to != to) continue;
    if (!(state.order_since[k] + model.order_constraints[k].min_lag <= t + kTickSlack)) return true;
  }
  return false;
}

// Notes the time of every order constraint's `before` transition that happened for the first time.
void note_order(const SkillModel& model, ExecutorState& state, double t) {
  for (size_t k = 0; k < model.order_constraints.size(); ++k) {
    const TransitionId& before = model.order_constraints[k].before;
    if (std::isnan(state.order_since[k]) && state.counts[before.flow](before.from, before.to) > 0)
      state.order_since[k] = t;
  }
}

void enter(FlowState& f, int node, double t) {
  f.node = node;
  f.entered_at = t;
  f.time_in_node = 0.0;
  f.pending = -1;
  f.status = FlowStatus::running;
  f.switched = true;
}

void take_edge(ExecutorState& state, int c, int to, double t) {
  FlowState& f = state.flows[c];
  state.counts[c](f.node, to) += 1;
  const int from = f.node;
  enter(f, to, t);
  f.previous = from;
}

// The combination approach: the higher-level classifier of the active combination decides, and a
// change of combination switches every flow whose MP differs, on this tick.
StepResult step_combination(const SkillModel& model, ExecutorState& state, double t, const double* features) {
  if (state.combination < 0) {
    if (state.flows.empty() || t < state.flows[0].start_time) return StepResult::ok;
    state.combination = model.combination_initial;
    const CombinationNode& h = model.combinations[state.combination];
    for (size_t c = 0; c < state.flows.size(); ++c) enter(state.flows[c], h.mps[c], t);
  } else {
    const CombinationNode& h = model.combinations[state.combination];
    const int decided = decide(h.classifier, features, state.scratch);
    if (decided != kStay) {
      state.combination = h.successors[decided - 1];
      const CombinationNode& next = model.combinations[state.combination];
      for (size_t c = 0; c < state.flows.size(); ++c)
        if (next.mps[c] != state.flows[c].node) take_edge(state, static_cast<int>(c), next.mps[c], t);
    }
  }
  for (FlowState& f : state.flows)
    if (f.node >= 0) f.time_in_node = t - f.entered_at;
  return StepResult::ok;
}

// The hierarchical approach (Manschitz et al.): the active phase's classifier may switch the
// phase, and then every started flow enters the new phase's entry MP; otherwise each flow's own
// classifier within the phase decides for that flow alone, as in the implicit approach, so the
// flows of one phase keep no order among their transitions. The phase begins with the first flow;
// a flow starts at its own start time, in the entry MP of the phase active then.
StepResult step_hierarchy(const SkillModel& model, ExecutorState& state, double t, const double* features) {
  const int num_flows = static_cast<int>(state.flows.size());
  if (state.phase >= 0) {
    const PhaseNode& phase = model.phases[state.phase];
    const int decided = decide(phase.classifier, features, state.scratch);
    if (decided != kStay) {
      state.phase = phase.successors[decided - 1];
      const PhaseNode& next = model.phases[state.phase];
      for (int c = 0; c < num_flows; ++c) {
        const int entry = next.flows[c].entry;
        if (state.flows[c].node >= 0 && state.flows[c].node != entry) take_edge(state, c, entry, t);
      }
    } else {
      for (int c = 0; c < num_flows; ++c) {
        FlowState& f = state.flows[c];
        if (f.node < 0) continue;
        const PhaseMp* mp = phase.flows[c].find(f.node);
        f.decided = mp != nullptr ? decide(mp->classifier, features, state.scratch) : kStay;
        if (f.decided != kStay) take_edge(state, c, mp->successors[f.decided - 1], t);
      }
    }
  }
  for (int c = 0; c < num_flows; ++c) {
    FlowState& f = state.flows[c];
    if (f.node >= 0 || t < f.start_time) continue;
    if (state.phase < 0) state.phase = model.phase_initial;
    enter(f, model.phases[state.phase].flows[c].entry, t);
  }
  for (FlowState& f : state.flows)
    if (f.node >= 0) f.time_in_node = t - f.entered_at;
  return StepResult::ok;
}

}  // namespace

StepResult step(const SkillModel& model, ExecutorState& state, double t, const double* features, int size) {
  const int num_flows = static_cast<int>(state.flows.size());
  state.num_fired = 0;
  for (FlowState& f : state.flows) f.switched = false;
  if (size != static_cast<int>(model.task.features.size()) || features == nullptr) return StepResult::wrong_size;
  bool finite = std::isfinite(t);
  for (int i = 0; i < size && finite; ++i) finite = std::isfinite(features[i]);
  if (!finite) {
    for (FlowState& f : state.flows)
      if (f.status != FlowStatus::not_started) f.status = FlowStatus::rejected;
    return StepResult::input_rejected;
  }
  if (state.has_last_t && !(t > state.last_t)) return StepResult::time_not_increasing;
  state.last_t = t;
  state.has_last_t = true;
  // A flow held by a rejected input runs (or waits) again.
  for (FlowState& f : state.flows)
    if (f.node >= 0 && f.status == FlowStatus::rejected)
      f.status = f.pending >= 0 ? FlowStatus::waiting : FlowStatus::running;
  if (model.approach == Approach::hierarchical) return step_hierarchy(model, state, t, features);
  if (model.approach == Approach::combination) return step_combination(model, state, t, features);

  // 1. Decide, for every flow that was already running.
  for (int c = 0; c < num_flows; ++c) {
    FlowState& f = state.flows[c];
    if (f.node < 0) continue;
    const ModelNode& node = model.flows[c].nodes[f.node];
    f.decided = decide(node.classifier, features, state.scratch);
  }
  state.group_votes = state.group_gated;  // same size: copies, no allocation

  // 2. Free transitions switch now; gated ones latch and vote.
  for (int c = 0; c < num_flows; ++c) {
    FlowState& f = state.flows[c];
    if (f.node < 0) continue;
    const ModelNode& node = model.flows[c].nodes[f.node];
    const int chosen = f.decided == kStay ? -1 : node.successors[f.decided - 1];
    if (f.pending < 0 && chosen >= 0) {
      f.pending = chosen;
      f.status = FlowStatus::waiting;
    }
    // A latched transition outside the gate goes as soon as its order constraints allow.
    if (f.pending >= 0 && gate_of(state, c, f.node, f.pending) < 0 &&
        !order_blocked(model, state, c, f.node, f.pending, t))
      take_edge(state, c, f.pending, t);
  }
  // 3. A group fires when every member flow is latched on one of its member transitions (a flow
  // may have alternative entries into one MP) and votes for it.
  const int F = num_flows;
  std::fill(state.flow_ready.begin(), state.flow_ready.end(), std::uint8_t{0});
  for (const auto& e : state.gates) {
    const FlowState& f = state.flows[e.id.flow];
    const bool ready = f.node == e.id.from && f.pending == e.id.to && f.decided != kStay &&
                       model.flows[e.id.flow].nodes[f.node].successors[f.decided - 1] == e.id.to &&
                       !order_blocked(model, state, e.id.flow, e.id.from, e.id.to, t);
    if (ready) state.flow_ready[static_cast<size_t>(e.group * F + e.id.flow)] = 1;
  }
  for (int g = 0; g < static_cast<int>(state.group_votes.size()); ++g) {
    for (int c = 0; c < F && state.group_votes[g] != 0; ++c) {
      const size_t k = static_cast<size_t>(g * F + c);
      if (state.group_flows[k] != 0 && state.flow_ready[k] == 0) state.group_votes[g] = 0;
    }
  }
  for (int g = 0; g < static_cast<int>(state.group_votes.size()); ++g) {
    if (state.group_votes[g] == 0) continue;
    for (const auto& e : state.gates) {
      const FlowState& f = state.flows[e.id.flow];
      if (e.group == g && f.node == e.id.from && f.pending == e.id.to) take_edge(state, e.id.flow, e.id.to, t);
    }
    state.fired_groups[state.num_fired++] = g;
  }
  // Without the gate, report a group whose member flows all switched on this tick along one of
  // their member transitions.
  if (!model.joint_gate) {
    for (int g = 0; g < static_cast<int>(model.sync_groups.size()); ++g) {
      std::fill(state.flow_ready.begin(), state.flow_ready.end(), std::uint8_t{0});
      bool any = false;
      for (const TransitionId& id : model.sync_groups[g]) {
        if (id.is_start()) continue;
        any = true;
        const FlowState& f = state.flows[id.flow];
        if (f.switched && f.node == id.to && f.previous == id.from) state.flow_ready[static_cast<size_t>(id.flow)] = 1;
      }
      bool all = any;
      for (const TransitionId& id : model.sync_groups[g])
        if (!id.is_start()) all = all && state.flow_ready[static_cast<size_t>(id.flow)] != 0;
      if (all) state.fired_groups[state.num_fired++] = g;
    }
  }

  note_order(model, state, t);

  // A flow in the MP before a sync group's transition for longer than stall_after is stalled: the
  // group is not coming. It goes on as before; the group still fires only whole.
  if (model.stall_after > 0.0) {
    for (int c = 0; c < num_flows; ++c) {
      FlowState& f = state.flows[c];
      if (f.node >= 0 && !f.switched && t - f.entered_at > model.stall_after && state.before_group[c][f.node] != 0)
        f.status = FlowStatus::stalled;
    }
  }

  // 4. Start the flows whose time has come.
  for (int c = 0; c < num_flows; ++c) {
    FlowState& f = state.flows[c];
    if (f.node < 0 && t >= f.start_time) enter(f, model.flows[c].initial_node, t);
  }
  for (FlowState& f : state.flows)
    if (f.node >= 0) f.time_in_node = t - f.entered_at;
  return StepResult::ok;
}

bool group_switched_incomplete(const SkillModel& model, const ExecutorState& state) {
  for (const auto& group : model.sync_groups) {
    bool any = false, all = true;
    for (size_t c = 0; c < model.flows.size(); ++c) {
      bool member = false, took = false;
      for (const TransitionId& id : group) {
        if (id.is_start() || id.flow != static_cast<int>(c)) continue;
        member = true;
        const FlowState& f = state.flows[c];
        took = took || (f.switched && f.previous == id.from && f.node == id.to);
      }
      if (!member) continue;
      any = any || took;
      all = all && took;
    }
    if (any && !all) return true;
  }
  return false;
}

}  // namespace seqsync
