#include "seqsync/eval/reproduce.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <random>

#include "seqsync/data/error.hpp"
#include "seqsync/data/option_text.hpp"
#include "seqsync/data/text_fields.hpp"
#include "seqsync/learn/switch_score.hpp"

namespace seqsync::eval {

std::string check(const ReproduceConfig& config, const SkillModel& model) {
  if (config.start_offsets.size() > model.flows.size()) return "more start offsets than flows";
  for (double s : config.start_offsets)
    if (!std::isfinite(s) || s < 0.0) return "start offsets must be finite and non-negative";
  if (!std::isfinite(config.noise) || config.noise < 0.0) return "noise must be a non-negative number of metres";
  if (config.nan_feature < 0 || config.nan_feature >= static_cast<int>(model.task.features.size()))
    return "nan_feature out of range";
  return "";
}

std::string failure_reason(const ReproduceRun& run) {
  if (run.outcome.success()) return "";
  if (run.rejected_steps > 0 && run.outcome.reason == sim::kTimeout) return "invalid_input";
  return run.outcome.reason;
}

sim::MovementPrimitive primitive_of(const SkillModel& model, int flow, int node) {
  const ModelNode& n = model.flows[flow].nodes[node];
  sim::MovementPrimitive mp;
  mp.name = n.mp;
  mp.frame = n.goal_frame;
  mp.max_speed = n.max_speed;  // 0: the simulation's default
  for (int a = 0; a < 3 && a < n.goal.size(); ++a) mp.goal[a] = n.goal[a];
  // A learned grip command is the mean of 0/1 samples at the segments' ends: closed from 0.5.
  mp.grip = n.goal.size() > 3 && n.goal[3] >= 0.5;
  return mp;
}

Fault parse_fault(const std::string& text, const Task& task) {
  const auto fail = [&](const std::string& what) -> void {
    throw ConfigError("--fault " + quoted_value(text) + ": " + what +
                      " (block:FLOW:AT:SECONDS, freeze:FEATURE:AT:TICKS, drop:FEATURE:AT:TICKS, nan:AT:TICKS, "
                      "delay:FLOW:SECONDS, knock:AT[:VX,VY,VZ])");
  };
  std::vector<std::string> parts;
  for (size_t begin = 0;;) {
    const size_t colon = text.find(':', begin);
    parts.push_back(text.substr(begin, colon == std::string::npos ? std::string::npos : colon - begin));
    if (colon == std::string::npos) break;
    begin = colon + 1;
  }
  Fault f;
  f.text = text;
  const std::string& kind = parts[0];
  const auto number = [&](const std::string& s, const char* what, double lo, double hi) {
    double v = 0.0;
    if (!parse_decimal(s, v) || v < lo || v > hi)
      fail(std::string(what) + " must be a number in [" + number_text(lo) + ", " + number_text(hi) + "], got " +
           quoted_value(s));
    return v;
  };
  const auto flow = [&](const std::string& s) {
    const int c = task.flow_index(s);
    if (c < 0) fail("unknown flow " + quoted_value(s) + " (flows: " + flow_list(task) + ")");
    return c;
  };
  const auto feature_and_ticks = [&]() {
    if (parts.size() < 4) fail("expected " + kind + ":FEATURE:AT:TICKS");
    std::string name = parts[1];  // a feature name may hold ':'
    for (size_t k = 2; k + 2 < parts.size(); ++k) name += ":" + parts[k];
    f.feature = task.feature_index(name);
    if (f.feature < 0) fail("unknown feature " + quoted_value(name));
    f.at = number(parts[parts.size() - 2], "AT", 0.0, 3600.0);
    f.ticks = static_cast<int>(number(parts.back(), "TICKS", 1.0, 1e6));
  };
  if (kind == "block") {
    if (parts.size() != 4) fail("expected block:FLOW:AT:SECONDS");
    f.kind = Fault::Kind::block;
    f.flow = flow(parts[1]);
    f.at = number(parts[2], "AT", 0.0, 3600.0);
    f.seconds = number(parts[3], "SECONDS", 0.0, 3600.0);
  } else if (kind == "freeze" || kind == "drop") {
    f.kind = kind == "freeze" ? Fault::Kind::freeze : Fault::Kind::drop;
    feature_and_ticks();
  } else if (kind == "nan") {
    if (parts.size() != 3) fail("expected nan:AT:TICKS");
    f.kind = Fault::Kind::nan;
    f.at = number(parts[1], "AT", 0.0, 3600.0);
    f.ticks = static_cast<int>(number(parts[2], "TICKS", 1.0, 1e6));
  } else if (kind == "delay") {
    if (parts.size() != 3) fail("expected delay:FLOW:SECONDS");
    f.kind = Fault::Kind::delay;
    f.flow = flow(parts[1]);
    f.seconds = number(parts[2], "SECONDS", 0.0, kMaxFaultDelay);
  } else if (kind == "knock") {
    if (parts.size() != 2 && parts.size() != 3) fail("expected knock:AT[:VX,VY,VZ]");
    f.kind = Fault::Kind::knock;
    f.at = number(parts[1], "AT", 0.0, 3600.0);
    if (parts.size() == 3) {
      const std::vector<std::string> v = split_list(parts[2]);
      if (v.size() != 3) fail("expected a velocity VX,VY,VZ in m/s");
      for (int a = 0; a < 3; ++a) f.velocity[a] = number(v[static_cast<size_t>(a)], "a velocity", -100.0, 100.0);
    }
  } else {
    fail("unknown fault kind " + quoted_value(kind));
  }
  return f;
}

namespace {

// Gives the scene's first object a sudden velocity (a knock), through MuJoCo's state.
void knock_object(sim::Simulation& sim, const Eigen::Vector3d& velocity) {
  if (sim.scene().objects().empty()) return;
  const int dof = sim.scene().objects()[0].dof;
  mjData* d = sim.mujoco_data();
  for (int a = 0; a < 3; ++a) d->qvel[dof + a] = velocity[a];
}

// Appends every flow's switch score at this tick: the classifier of the node it runs before the
// step decides, on the features the executor is about to see (NaN before the start or without a
// classifier of the node's own).
void record_switch_scores(const SkillModel& model, const ExecutorState& state, const double* seen,
                          DecisionScratch& scratch, ReproduceRun& run) {
  for (size_t c = 0; c < model.flows.size(); ++c) {
    const int node = state.flows[c].node;
    const TransitionClassifier* classifier = node >= 0 ? &model.flows[c].nodes[node].classifier : nullptr;
    const bool scored = classifier != nullptr && classifier->kind != ClassifierKind::terminal;
    run.switch_scores[c].push_back(scored ? switch_score(*classifier, seen, scratch) : std::nan(""));
  }
}

}  // namespace

ReproduceRun reproduce(const SkillModel& model, sim::Simulation& sim, const ReproduceConfig& config) {
  if (const std::string s = check(config, model); !s.empty()) throw ConfigError(s);
  if (const std::string s = check_feature_names(model, sim.task().features); !s.empty())
    throw ConfigError("the model does not fit the " + sim.scene().name() + " scene: " + s);
  for (size_t c = 0; c < model.flows.size(); ++c) {
    const ModelFlow& f = model.flows[c];
    const bool gripper = c < sim.scene().arms().size() && sim.scene().arms()[c].gripper >= 0;
    for (const ModelNode& n : f.nodes)
      if (n.goal.size() != (gripper ? 4 : 3))
        throw ConfigError("flow " + f.name +
                          (gripper ? ": MP goals must be a hand position and a grip command (4 values)"
                                   : ": MP goals must be 3-D hand positions"));
  }

  for (const Fault& f : config.faults) {
    if ((f.flow >= static_cast<int>(model.flows.size())) || f.feature >= static_cast<int>(model.task.features.size()))
      throw ConfigError("--fault " + quoted_value(f.text) + ": not a flow or feature of the model");
  }

  sim.reset();
  ExecutorState state(model);
  std::vector<double> starts(model.flows.size(), 0.0);
  for (size_t c = 0; c < config.start_offsets.size(); ++c) starts[c] = config.start_offsets[c];
  for (const Fault& f : config.faults)
    if (f.kind == Fault::Kind::delay) starts[static_cast<size_t>(f.flow)] += f.seconds;
  reset(model, state, starts);

  const sim::SceneSpec& scene = sim.scene().spec();
  ErrorJudge judge(scene, map_to_truth(model, ground_truth(scene)), sim.control_period());

  // Position features get noise; contacts do not.
  const int d = static_cast<int>(model.task.features.size());
  std::vector<bool> noisy(d, true);
  for (const FlowSpec& f : model.task.flows)
    for (int i : f.contacts) noisy[i] = false;
  std::mt19937_64 rng(config.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);

  ReproduceRun run;
  run.nodes.resize(model.flows.size());
  run.stalled_at.assign(model.flows.size(), std::nan(""));
  run.stalled_since.assign(model.flows.size(), std::nan(""));
  // Faults: ticks done per fault, the frozen values, and which arms are held still.
  std::vector<int> fault_ticks(config.faults.size(), 0);
  std::vector<double> frozen(config.faults.size(), 0.0);
  std::vector<bool> blocked(model.flows.size(), false);

  run.features.name = "features.csv";
  std::vector<double> truth_x(d), seen(d);
  std::vector<double> columns;  // d per tick: the true features
  std::vector<double> qpos;     // nq per tick
  const int nq = sim.mujoco_model()->nq, nu = sim.mujoco_model()->nu;
  std::vector<double> controls;  // nu per completed tick (config.record_controls)
  std::vector<int> nodes(model.flows.size(), -1);
  DecisionScratch score_scratch;
  if (config.record_switch_scores) {
    run.switch_scores.resize(model.flows.size());
    for (const ModelFlow& f : model.flows)
      for (const ModelNode& n : f.nodes) score_scratch.reserve(n.classifier);
  }
  const double timeout = sim.timeout();
  while (!sim.outcome().decided() && sim.time() < timeout + 1e-9) {
    const double t = sim.time();
    sim.features(truth_x.data(), d);
    for (int i = 0; i < d; ++i)
      seen[i] = truth_x[i] + (noisy[i] && config.noise > 0.0 ? config.noise * gauss(rng) : 0.0);
    if (config.nan_from >= 0.0 && t >= config.nan_from) seen[config.nan_feature] = std::nan("");
    for (size_t k = 0; k < config.faults.size(); ++k) {
      const Fault& f = config.faults[k];
      if (f.kind == Fault::Kind::block) {
        const bool on = t >= f.at && t < f.at + f.seconds;
        if (on != blocked[f.flow]) sim.set_held(f.flow, on);
        blocked[f.flow] = on;
        continue;
      }
      if (f.kind == Fault::Kind::delay || t < f.at) continue;
      if (f.kind == Fault::Kind::knock) {
        if (t < f.at + sim.control_period() / 2) knock_object(sim, f.velocity);
        continue;
      }
      if (fault_ticks[k] >= f.ticks) continue;
      if (fault_ticks[k]++ == 0) frozen[k] = seen[f.feature >= 0 ? f.feature : 0];
      if (f.kind == Fault::Kind::freeze) seen[f.feature] = frozen[k];
      if (f.kind == Fault::Kind::drop) seen[f.feature] = std::nan("");
      if (f.kind == Fault::Kind::nan) std::fill(seen.begin(), seen.end(), std::nan(""));
    }
    if (config.record_switch_scores) record_switch_scores(model, state, seen.data(), score_scratch, run);
    const StepResult r = step(model, state, t, seen.data(), d);
    if (r == StepResult::input_rejected) ++run.rejected_steps;
    std::string switched;
    for (size_t c = 0; c < model.flows.size(); ++c) {
      const FlowState& f = state.flows[c];
      if (f.switched && nodes[c] >= 0 && config.on_switch) {
        switched += (switched.empty() ? "" : ", ") + model.flows[c].name + ": " + model.flows[c].nodes[nodes[c]].mp +
                    " -> " + model.flows[c].nodes[f.node].mp;
      }
      if (f.switched) {
        run.switches.push_back({static_cast<int>(c), nodes[c], f.node, t, run.ticks});
        sim.set_primitive(static_cast<int>(c), primitive_of(model, static_cast<int>(c), f.node));
      }
      if (f.status == FlowStatus::stalled && std::isnan(run.stalled_at[c])) {
        run.stalled_at[c] = t;
        run.stalled_since[c] = f.entered_at;
      }
      nodes[c] = f.node;
      run.nodes[c].push_back(f.node);
    }
    if (!switched.empty()) config.on_switch(sim, switched);
    for (int k = 0; k < state.num_fired; ++k) run.sync_events.push_back({state.fired_groups[k], run.ticks, t});
    run.sync_group_violations += group_switched_incomplete(model, state) ? 1 : 0;
    run.t.push_back(t);
    columns.insert(columns.end(), truth_x.begin(), truth_x.end());
    qpos.insert(qpos.end(), sim.mujoco_data()->qpos, sim.mujoco_data()->qpos + nq);
    judge.observe(run.ticks, sim, nodes);
    if (config.knock_at >= 0.0 && t >= config.knock_at && t < config.knock_at + sim.control_period() / 2)
      knock_object(sim, config.knock_velocity);
    ++run.ticks;
    if (sim.control_tick() != sim::SimStatus::ok) break;
    if (config.record_controls) controls.insert(controls.end(), sim.mujoco_data()->ctrl, sim.mujoco_data()->ctrl + nu);
  }
  run.outcome = sim.outcome();
  if (!run.outcome.decided()) {
    run.outcome.status = sim::OutcomeStatus::failure;
    run.outcome.reason = sim.error().empty() ? sim::kTimeout : sim::kSimError;
    run.outcome.time = sim.time();
    run.outcome.detail = sim.error().empty() ? "not finished within the time limit" : sim.error();
  }
  run.duration = sim.time();
  judge.finish(run.outcome.success());
  run.error_cases = judge.cases();
  run.error_notes = judge.notes();
  run.sync_gaps = judge.sync_gaps();

  // The recorded features, labelled with the active MPs (a flow not yet started: its initial MP).
  const int n = static_cast<int>(run.t.size());
  run.features.t = Eigen::Map<const Eigen::VectorXd>(run.t.data(), n);
  run.features.F = Eigen::Map<const Eigen::MatrixXd>(columns.data(), d, n);
  run.qpos = Eigen::Map<const Eigen::MatrixXd>(qpos.data(), nq, n);
  run.controls = Eigen::Map<const Eigen::MatrixXd>(controls.data(), nu,
                                                   static_cast<Eigen::Index>(controls.size()) / std::max(nu, 1));
  run.features.labels.resize(model.flows.size());
  for (size_t c = 0; c < model.flows.size(); ++c)
    for (int i = 0; i < n; ++i)
      run.features.labels[c].push_back(run.nodes[c][i] >= 0 ? run.nodes[c][i] : model.flows[c].initial_node);
  return run;
}

}  // namespace seqsync::eval
