#include "seqsync/eval/ground_truth.hpp"

#include <algorithm>
#include <cstdio>

namespace seqsync::eval {

GroundTruth ground_truth(const sim::SceneSpec& scene) {
  GroundTruth g;
  for (size_t c = 0; c < scene.arms.size(); ++c) {
    g.flows.push_back(scene.arms[c].flow);
    std::vector<std::string> order;
    for (int mp : scene.order[c]) order.push_back(scene.arms[c].mps[static_cast<size_t>(mp)].name);
    g.order.push_back(std::move(order));
  }
  g.sync_points = scene.sync_points;
  return g;
}

std::vector<std::vector<int>> map_to_truth(const SkillModel& model, const GroundTruth& truth) {
  std::vector<std::vector<int>> map(model.flows.size());
  for (size_t c = 0; c < model.flows.size(); ++c) {
    const ModelFlow& f = model.flows[c];
    map[c].assign(f.nodes.size(), -1);
    if (c >= truth.order.size()) continue;
    const auto& order = truth.order[c];
    bool by_name = false;
    for (size_t n = 0; n < f.nodes.size(); ++n) {
      const auto it = std::find(order.begin(), order.end(), f.nodes[n].mp);
      if (it != order.end()) {
        map[c][n] = static_cast<int>(it - order.begin());
        by_name = true;
      }
    }
    if (by_name) continue;
    // Generated names: walk the most frequent path from the initial node.
    int node = f.initial_node;
    for (int k = 0; k < static_cast<int>(order.size()) && node >= 0 && map[c][node] < 0; ++k) {
      map[c][node] = k;
      int next = -1, best = -1;
      for (const ModelTransition& t : f.transitions) {
        if (t.id.from == node && t.demonstrations > best) {
          best = t.demonstrations;
          next = t.id.to;
        }
      }
      node = next;
    }
  }
  return map;
}

bool ErrorJudge::switch_condition(const sim::Simulation& sim, int flow, double t) {
  const int k = active_[static_cast<size_t>(flow)];
  const auto& conditions = scene_.switch_conditions[static_cast<size_t>(flow)];
  if (k < 0 || k + 1 >= static_cast<int>(conditions.size())) return false;
  sim::ConditionInputs in = sim.condition_inputs();
  in.active = active_mp_.data();
  in.started = started_.data();
  in.max_mps = max_mps_;
  in.t = t;
  in.judge = true;
  in.judge_tolerance = scene_.judge.reach_tolerance;
  in.judge_speed = scene_.judge.reach_speed;
  return state_.evaluate(scene_.conditions, conditions[static_cast<size_t>(k) + 1], in);
}

ErrorCases& ErrorCases::operator+=(const ErrorCases& o) {
  early += o.early;
  late += o.late;
  wrong_successor += o.wrong_successor;
  async_sync_point += o.async_sync_point;
  stuck += o.stuck;
  return *this;
}

ErrorJudge::ErrorJudge(const sim::SceneSpec& scene, std::vector<std::vector<int>> node_to_truth, double control_period)
    : scene_(scene),
      truth_(ground_truth(scene)),
      state_(scene.conditions),
      node_to_truth_(std::move(node_to_truth)),
      period_(control_period) {
  const size_t flows = truth_.order.size();
  for (const auto& arm : scene.arms) max_mps_ = std::max(max_mps_, static_cast<int>(arm.mps.size()));
  active_mp_.assign(flows, -1);
  started_.assign(flows * static_cast<size_t>(max_mps_), -1.0);
  node_.assign(flows, -1);
  active_.assign(flows, -1);
  held_since_.assign(flows, -1);
  held_ever_.assign(flows, false);
  late_counted_.assign(flows, false);
  early_switch_.assign(flows, false);
  switch_tick_.resize(flows);
  for (size_t c = 0; c < flows; ++c) switch_tick_[c].assign(truth_.order[c].size(), -1);
}

void ErrorJudge::note(long tick, int flow, const std::string& what) {
  char buf[32];
  if (tick >= 0)
    std::snprintf(buf, sizeof(buf), "%.2f s ", static_cast<double>(tick) * period_);
  else
    std::snprintf(buf, sizeof(buf), "end: ");
  notes_.push_back(buf + (flow >= 0 ? truth_.flows[flow] + ": " : std::string()) + what);
}

void ErrorJudge::observe(long tick, const sim::Simulation& sim, const std::vector<int>& nodes) {
  const size_t flows = node_.size();
  for (size_t c = 0; c < flows; ++c) {
    if (nodes[c] == node_[c]) continue;
    const int to = nodes[c] >= 0 ? node_to_truth_[c][nodes[c]] : -1;
    if (node_[c] >= 0) {
      // A switch: judge it against the truth.
      const int from = active_[c];
      auto name = [&](int k) { return k >= 0 ? truth_.order[c][k] : std::string("?"); };
      if (from < 0 || to != from + 1) {
        ++cases_.wrong_successor;
        note(tick, static_cast<int>(c), "wrong successor " + name(from) + " -> " + name(to));
      } else if (!held_ever_[c]) {
        ++cases_.early;
        early_switch_[c] = true;
        note(tick, static_cast<int>(c), "early " + name(from) + " -> " + name(to));
      }
    }
    if (to >= 0 && switch_tick_[c][to] < 0) switch_tick_[c][to] = tick;
    node_[c] = nodes[c];
    active_[c] = to;
    active_mp_[c] = to >= 0 ? scene_.order[c][static_cast<size_t>(to)] : -1;
    if (to >= 0 && started_[c * static_cast<size_t>(max_mps_) + static_cast<size_t>(active_mp_[c])] < 0.0)
      started_[c * static_cast<size_t>(max_mps_) + static_cast<size_t>(active_mp_[c])] =
          static_cast<double>(tick) * period_;
    held_since_[c] = -1;
    held_ever_[c] = false;
    late_counted_[c] = false;
  }
  // Conditions for leaving the current MPs, judged on the state this tick.
  for (size_t c = 0; c < flows; ++c) {
    if (active_[c] < 0) continue;
    if (switch_condition(sim, static_cast<int>(c), static_cast<double>(tick) * period_)) {
      if (held_since_[c] < 0) held_since_[c] = tick;
      held_ever_[c] = true;
      const double patience = 1.0 + scene_.switch_waits[c][static_cast<size_t>(active_[c]) + 1];
      if (!late_counted_[c] && (tick - held_since_[c]) * period_ > patience) {
        ++cases_.late;
        late_counted_[c] = true;
        note(tick, static_cast<int>(c),
             "late: still in " + truth_.order[c][active_[c]] + " 1 s after the teacher would have switched");
      }
    } else {
      held_since_[c] = -1;
    }
  }
}

void ErrorJudge::finish(bool success) {
  const size_t flows = node_.size();
  for (size_t c = 0; c < flows; ++c) {
    const bool terminal = active_[c] >= 0 && active_[c] + 1 == static_cast<int>(truth_.order[c].size());
    if (terminal || active_[c] < 0 || success) continue;
    if (held_since_[c] >= 0 && !late_counted_[c]) {
      ++cases_.late;  // the condition held to the end without a switch
      note(-1, static_cast<int>(c),
           "late: still in " + truth_.order[c][active_[c]] + " at the end, its switch condition held");
    } else if (!held_ever_[c]) {
      bool other_early = false;
      for (size_t o = 0; o < flows; ++o) other_early = other_early || (o != c && early_switch_[o]);
      if (other_early) {
        ++cases_.stuck;
        note(-1, static_cast<int>(c), "stuck in " + truth_.order[c][active_[c]] + " after another flow switched early");
      }
    }
  }
  for (const auto& [a, b] : truth_.sync_points) {
    const long ta = switch_tick_[a.flow][a.from + 1];
    const long tb = switch_tick_[b.flow][b.from + 1];
    if ((ta >= 0 || tb >= 0) && ta != tb) {
      ++cases_.async_sync_point;
      note(-1, -1,
           "asynchronous " + truth_.order[a.flow][a.from + 1] + ": " + truth_.flows[a.flow] + " at tick " +
               std::to_string(ta) + ", " + truth_.flows[b.flow] + " at tick " + std::to_string(tb));
    }
  }
}

std::vector<std::optional<long>> ErrorJudge::sync_gaps() const {
  std::vector<std::optional<long>> gaps;
  for (const auto& [a, b] : truth_.sync_points) {
    const long ta = switch_tick_[a.flow][a.from + 1];
    const long tb = switch_tick_[b.flow][b.from + 1];
    if (ta < 0 || tb < 0)
      gaps.emplace_back(std::nullopt);
    else
      gaps.emplace_back(ta > tb ? ta - tb : tb - ta);
  }
  return gaps;
}

}  // namespace seqsync::eval
