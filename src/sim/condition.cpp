// Evaluation of scene conditions on a running simulation.
#include "seqsync/sim/condition.hpp"

#include <cmath>

#include "seqsync/sim/simulation.hpp"

namespace seqsync::sim {

void ConditionState::reset(const std::vector<Condition>& table) {
  since_.assign(table.size(), -1.0);
  latched_.assign(table.size(), 0);
}

bool ConditionState::evaluate(const std::vector<Condition>& table, int root, const ConditionInputs& in) {
  if (root < 0) return true;
  if (since_.size() != table.size()) reset(table);  // first use (sized once)
  return node(table, root, in);
}

namespace {

double started_at(const ConditionInputs& in, int flow, int mp) {
  return in.started[static_cast<size_t>(flow) * static_cast<size_t>(in.max_mps) + static_cast<size_t>(mp)];
}

bool reached(const Condition& c, const ConditionInputs& in) {
  if (in.active[c.flow] != c.mp) return false;
  const Simulation& sim = *in.sim;
  if (in.judge) {
    const double tol = std::max(c.tolerance, in.judge_tolerance);
    const double speed = std::max(c.hand_speed, in.judge_speed);
    return (sim.hand_position(c.flow) - sim.goal(c.flow)).norm() < tol && sim.hand_velocity(c.flow).norm() < speed;
  }
  const bool at = c.measure_hand ? (sim.hand_position(c.flow) - sim.goal(c.flow)).norm() < c.tolerance
                                 : sim.reference(c.flow).converged(sim.goal(c.flow), c.tolerance);
  return at && (c.hand_speed < 0.0 || sim.hand_velocity(c.flow).norm() < c.hand_speed);
}

}  // namespace

bool ConditionState::node(const std::vector<Condition>& table, int i, const ConditionInputs& in) {
  const Condition& c = table[static_cast<size_t>(i)];
  const Simulation* sim = in.sim;  // only the physical kinds look at it
  bool raw = false;
  switch (c.kind) {
    case ConditionKind::always:
      raw = true;
      break;
    case ConditionKind::all:
      raw = true;
      for (int k : c.children) raw = node(table, k, in) && raw;  // every child evaluated
      break;
    case ConditionKind::any:
      for (int k : c.children) raw = node(table, k, in) || raw;
      break;
    case ConditionKind::negation:
      raw = !node(table, c.children[0], in);
      break;
    case ConditionKind::ever:
      raw = node(table, c.children[0], in) || latched_[static_cast<size_t>(i)] != 0;
      break;
    case ConditionKind::active:
      raw = in.active[c.flow] == c.mp;
      break;
    case ConditionKind::started:
      raw = started_at(in, c.flow, c.mp) >= 0.0;
      break;
    case ConditionKind::reached:
      raw = reached(c, in);
      break;
    case ConditionKind::contact:
      raw = sim->touching(c.a, c.b);
      break;
    case ConditionKind::object_speed:
      raw = sim->object_velocity(c.object).norm() < c.value &&
            (c.value2 <= 0.0 || sim->object_angular_velocity(c.object).norm() < c.value2);
      break;
    case ConditionKind::inside: {
      const RegionSpec& r = sim->scene().spec().regions[static_cast<size_t>(c.region)];
      const Eigen::Vector3d p = sim->object_position(c.object);
      raw = (p.array() > r.min.array()).all() && (p.array() < r.max.array()).all();
      break;
    }
    case ConditionKind::object_above:
    case ConditionKind::object_below: {
      const double z = sim->object_position(c.object).z();
      const double ref = c.value + (c.from_start ? sim->object_start(c.object).z() : 0.0);
      raw = c.kind == ConditionKind::object_above ? z > ref : z < ref;
      break;
    }
    case ConditionKind::tracking_error:
      if (c.flow >= 0) {
        raw = sim->tracking_error(c.flow) > c.value;
      } else {
        for (int f = 0; f < sim->num_flows(); ++f) raw = raw || sim->tracking_error(f) > c.value;
      }
      break;
    case ConditionKind::started_apart: {
      const double a = started_at(in, c.flow, c.mp), b = started_at(in, c.flow2, c.mp2);
      if (a >= 0.0 && b >= 0.0)
        raw = std::abs(a - b) > c.value;
      else if (a >= 0.0)
        raw = in.t - a > c.value;
      else if (b >= 0.0)
        raw = in.t - b > c.value;
      break;
    }
    case ConditionKind::order_broken:
      if (c.flow >= 0) {
        raw = in.order_broken[c.flow] != 0;
      } else {
        for (int f = 0; f < in.flows; ++f) raw = raw || in.order_broken[f] != 0;
      }
      break;
  }
  if (c.kind == ConditionKind::ever && raw) latched_[static_cast<size_t>(i)] = 1;
  if (c.hold <= 0.0) return raw;
  double& since = since_[static_cast<size_t>(i)];
  if (!raw) {
    since = -1.0;
    return false;
  }
  if (since < 0.0) since = in.t;
  return in.t - since >= c.hold - 1e-9;
}

}  // namespace seqsync::sim
