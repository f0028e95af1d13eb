// The scripted teacher: the scene file's steps driving the Simulation, recording labelled
// demonstrations.
#include "seqsync/sim/teacher.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "seqsync/data/error.hpp"
#include "seqsync/data/memory.hpp"
#include "seqsync/data/random.hpp"
#include "seqsync/sim/simulation.hpp"

namespace seqsync::sim {

const char* to_string(TeacherKind kind) { return kind == TeacherKind::human ? "human" : "scripted"; }

bool parse_teacher_kind(const std::string& name, TeacherKind& kind) {
  if (name == "scripted")
    kind = TeacherKind::scripted;
  else if (name == "human")
    kind = TeacherKind::human;
  else
    return false;
  return true;
}

std::string check(const TeacherConfig& config) {
  if (!config.scene) return "no scene";
  if (config.demonstrations < 1 || config.demonstrations > 10000) return "demonstrations must be in [1, 10000]";
  if (!(config.control_rate_hz >= 10.0 && config.control_rate_hz <= 500.0))
    return "control rate must be in [10, 500] Hz";
  if (!(config.max_duration >= 0.0 && config.max_duration <= 600.0)) return "max duration must be in [0, 600] s";
  return "";
}

std::uint64_t teaching_bytes(const TeacherConfig& config) {
  const SceneSpec& spec = config.scene->spec();
  const double seconds = config.max_duration > 0.0 ? config.max_duration : spec.teacher.max_duration;
  const Task task = scene_task(spec, config.control_rate_hz);
  const double qpos = config.record_qpos ? config.scene->mujoco_model()->nq : 0;
  return recording_bytes(config.demonstrations, config.control_rate_hz, seconds,
                         static_cast<double>(task.features.size() + 1 + task.flows.size()) + qpos);
}

namespace {

constexpr std::uint64_t kTeacherStream = 0x7465616368ULL;   // "teach"
constexpr std::uint64_t kReactionStream = 0x7265616374ULL;  // "react"

// The reaction times of demonstration `m`, per flow and step: 0 for the scripted teacher and for
// a flow's first step (the start of the demonstration), otherwise a log-normal draw (the classic
// model of human reaction times) with the scene's mean and standard deviation, capped. A stream
// of their own, so the human-like teacher's waits, jitter and scatter are the scripted teacher's.
std::vector<std::vector<double>> reaction_times(const TeacherConfig& config, const TeacherVariant& variant, int m) {
  const TeacherSpec& teacher = config.scene->spec().teacher;
  const double mean = teacher.reaction_mean, sd = teacher.reaction_std;
  // log X ~ N(mu, sigma^2) with E[X] = mean, Var[X] = sd^2.
  const double sigma2 = mean > 0.0 ? std::log1p(sd * sd / (mean * mean)) : 0.0;
  const double mu = mean > 0.0 ? std::log(mean) - sigma2 / 2.0 : 0.0, sigma = std::sqrt(sigma2);
  SeededRandom rng(derive_seed(config.seed, kReactionStream, static_cast<std::uint64_t>(m)));
  std::vector<std::vector<double>> out(variant.flows.size());
  for (size_t c = 0; c < variant.flows.size(); ++c)
    for (size_t k = 0; k < variant.flows[c].size(); ++k) {
      const bool reacts = config.kind == TeacherKind::human && k > 0 && mean > 0.0;
      out[c].push_back(reacts ? std::min(teacher.reaction_max, std::exp(mu + sigma * rng.normal())) : 0.0);
    }
  return out;
}

// Recording and running one demonstration: the script decides, the simulation executes.
class Recorder {
 public:
  Recorder(Simulation& sim, DemoSet& set, std::string name, bool record_qpos)
      : sim_(sim), set_(set), record_qpos_(record_qpos) {
    demo_.name = std::move(name);
    d_ = static_cast<int>(sim.task().features.size());
    demo_.labels.resize(sim.num_flows());
    label_.assign(sim.num_flows(), -1);
  }
  // Activates `mp` in `flow` now (labels change on this tick).
  void activate(int flow, const MovementPrimitive& mp) {
    if (sim_.set_primitive(flow, mp) != SimStatus::ok) throw std::logic_error("teacher: bad primitive " + mp.name);
    label_[flow] = set_.intern_mp(flow, mp.name);
  }
  // Records this tick's features and labels, then advances the simulation by one tick.
  void record_and_tick() {
    times_.push_back(static_cast<double>(sim_.ticks()) / sim_.config().control_rate_hz);
    const size_t at = values_.size();
    values_.resize(at + d_);
    sim_.features(values_.data() + at, d_);
    if (record_qpos_) {
      const mjData* d = sim_.mujoco_data();
      qpos_.insert(qpos_.end(), d->qpos, d->qpos + sim_.mujoco_model()->nq);
    }
    for (int c = 0; c < sim_.num_flows(); ++c) demo_.labels[c].push_back(label_[c]);
    const SimStatus s = sim_.control_tick();
    if (s != SimStatus::ok) throw std::runtime_error("demonstration " + demo_.name + ": " + sim_.error());
  }
  Demonstration finish() {
    const int n = static_cast<int>(times_.size());
    demo_.t = Eigen::Map<const Eigen::VectorXd>(times_.data(), n);
    demo_.F = Eigen::Map<const Eigen::MatrixXd>(values_.data(), d_, n);
    return std::move(demo_);
  }
  Eigen::MatrixXd qpos() const {
    if (!record_qpos_) return {};
    const int nq = sim_.mujoco_model()->nq;
    return Eigen::Map<const Eigen::MatrixXd>(qpos_.data(), nq, static_cast<Eigen::Index>(qpos_.size()) / nq);
  }
  double t() const { return static_cast<double>(sim_.ticks()) / sim_.config().control_rate_hz; }

 private:
  Simulation& sim_;
  DemoSet& set_;
  Demonstration demo_;
  int d_ = 0;
  std::vector<int> label_;
  std::vector<double> times_, values_;
  bool record_qpos_ = false;
  std::vector<double> qpos_;  // nq per sample
};

// One demonstration: the variant's steps, flow by flow, until the outcome is decided.
void run_script(const SceneSpec& spec, Simulation& sim, Recorder& rec, SeededRandom& rng, const TeacherVariant& variant,
                const std::vector<std::vector<double>>& reaction, const Perturbation& perturbation,
                double max_duration) {
  const int flows = sim.num_flows();
  const TeacherSpec& teacher = spec.teacher;
  // The waits (with the reaction times), drawn up front so a perturbation does not change them.
  std::vector<std::vector<double>> wait(static_cast<size_t>(flows));
  for (int c = 0; c < flows; ++c) {
    const auto& steps = variant.flows[static_cast<size_t>(c)];
    for (size_t k = 0; k < steps.size(); ++k)
      wait[static_cast<size_t>(c)].push_back(rng.uniform(steps[k].wait_min, steps[k].wait_max) +
                                             reaction[static_cast<size_t>(c)][k]);
  }
  auto human = [&](MovementPrimitive mp) {
    if (teacher.goal_scatter > 0.0)
      for (int k = 0; k < 3; ++k) mp.goal[k] += rng.uniform(-teacher.goal_scatter, teacher.goal_scatter);
    if (teacher.omega_max > 0.0) mp.omega = rng.uniform(teacher.omega_min, teacher.omega_max);
    if (teacher.max_speed_max > 0.0) mp.max_speed = rng.uniform(teacher.max_speed_min, teacher.max_speed_max);
    return mp;
  };
  // The script's own view: when each flow's step fired (a perturbed activation comes later).
  std::vector<double> started(static_cast<size_t>(flows * sim.max_mps()), -1.0);
  std::vector<size_t> next(static_cast<size_t>(flows), 0);
  std::vector<double> ready_at(static_cast<size_t>(flows), -1.0);
  for (int c = 0; c < flows; ++c)  // a first step without a condition counts its wait from t = 0
    if (variant.flows[static_cast<size_t>(c)][0].when < 0) ready_at[static_cast<size_t>(c)] = 0.0;
  std::vector<double> late_at(static_cast<size_t>(flows), -1.0);
  std::vector<int> late_mp(static_cast<size_t>(flows), -1);
  ConditionState state(spec.conditions);
  const double half_tick = 0.5 / sim.config().control_rate_hz;
  double done_at = -1.0;
  while (true) {
    const double t = rec.t();
    for (int c = 0; c < flows; ++c) {
      if (late_mp[static_cast<size_t>(c)] >= 0 && t >= late_at[static_cast<size_t>(c)] - 1e-9) {
        rec.activate(
            c, human(spec.arms[static_cast<size_t>(c)].mps[static_cast<size_t>(late_mp[static_cast<size_t>(c)])]));
        late_mp[static_cast<size_t>(c)] = -1;
      }
    }
    ConditionInputs in = sim.condition_inputs();
    in.started = started.data();
    in.t = t;
    // Steps fire until none does: a flow that follows another's start switches on the same tick.
    for (bool fired = true; fired;) {
      fired = false;
      for (int c = 0; c < flows; ++c) {
        const auto& steps = variant.flows[static_cast<size_t>(c)];
        size_t& k = next[static_cast<size_t>(c)];
        if (k >= steps.size() || late_mp[static_cast<size_t>(c)] >= 0) continue;
        const TeacherStep& s = steps[k];
        double& ready = ready_at[static_cast<size_t>(c)];
        if (!state.evaluate(spec.conditions, s.when, in)) {
          ready = -1.0;
          continue;
        }
        if (ready < 0.0) ready = t;
        // Waits are rounded to the nearest control tick.
        if (t < ready + wait[static_cast<size_t>(c)][k] - half_tick - 1e-9) continue;
        const MovementPrimitive& mp = spec.arms[static_cast<size_t>(c)].mps[static_cast<size_t>(s.mp)];
        started[static_cast<size_t>(c * sim.max_mps() + s.mp)] = t;
        const bool late = perturbation.lead > 0.0 && mp.name == perturbation.mp && c != perturbation.early_flow;
        if (late) {
          late_mp[static_cast<size_t>(c)] = s.mp;
          late_at[static_cast<size_t>(c)] = t + perturbation.lead;
        } else {
          rec.activate(c, human(mp));
        }
        ++k;
        // A next step without a condition counts its wait from now.
        ready = k < steps.size() && steps[k].when < 0 ? t : -1.0;
        fired = true;
      }
    }
    if (sim.outcome().decided() && done_at < 0.0) done_at = t;
    if (done_at >= 0.0 && t >= done_at + teacher.end_delay - 1e-9) return;
    if (t >= max_duration) return;
    rec.record_and_tick();
  }
}

struct Trial {
  Demonstration demo;
  Outcome outcome;
  Eigen::MatrixXd qpos;  // with record_qpos
};

Trial run_demonstration(const TeacherConfig& config, int m, int count, DemoSet& set, const Perturbation& perturbation) {
  const SceneSpec& spec = config.scene->spec();
  SeededRandom rng(derive_seed(config.seed, kTeacherStream, static_cast<std::uint64_t>(m)));
  SimConfig sc;
  sc.control_rate_hz = config.control_rate_hz;
  const double max_duration = config.max_duration > 0.0 ? config.max_duration : spec.teacher.max_duration;
  sc.timeout = max_duration;
  for (const ObjectSpec& o : spec.objects) {
    Eigen::Vector3d offset;
    for (int k = 0; k < 3; ++k) offset[k] = o.jitter[k] > 0.0 ? rng.uniform(-o.jitter[k], o.jitter[k]) : 0.0;
    sc.object_offsets.push_back(offset);
  }
  Simulation sim(config.scene, sc);
  Recorder rec(sim, set, demo_file_name(m, count), config.record_qpos);
  const TeacherVariant& variant = spec.teacher.variants[static_cast<size_t>(m) % spec.teacher.variants.size()];
  run_script(spec, sim, rec, rng, variant, reaction_times(config, variant, m), perturbation, max_duration);
  Outcome outcome = sim.outcome();
  if (!outcome.decided()) {
    outcome.status = OutcomeStatus::failure;
    outcome.reason = kTimeout;
    outcome.time = sim.time();
    outcome.detail = "not finished within " + std::to_string(max_duration) + " s";
  }
  Eigen::MatrixXd qpos = rec.qpos();
  return {rec.finish(), outcome, std::move(qpos)};
}

DemoSet empty_set(const TeacherConfig& config) {
  const SceneSpec& spec = config.scene->spec();
  DemoSet set;
  set.task = scene_task(spec, config.control_rate_hz);
  set.mp_names.resize(set.task.flows.size());
  // MP ids in script order, whatever happens first in the recordings.
  for (size_t c = 0; c < spec.order.size(); ++c)
    for (int mp : spec.order[c]) set.intern_mp(static_cast<int>(c), spec.arms[c].mps[static_cast<size_t>(mp)].name);
  return set;
}

}  // namespace

TeacherRun teach(const TeacherConfig& config) {
  if (const std::string s = check(config); !s.empty()) throw ConfigError(s);
  TeacherRun run;
  run.set = empty_set(config);
  for (int m = 0; m < config.demonstrations; ++m) {
    Trial trial = run_demonstration(config, m, config.demonstrations, run.set, {});
    run.set.demos.push_back(std::move(trial.demo));
    run.outcomes.push_back(trial.outcome);
    if (config.record_qpos) run.qpos.push_back(std::move(trial.qpos));
  }
  return run;
}

Outcome run_trial(const TeacherConfig& config, int index, const Perturbation& perturbation) {
  if (const std::string s = check(config); !s.empty()) throw ConfigError(s);
  const SceneSpec& spec = config.scene->spec();
  if (!perturbation.mp.empty()) {
    int flows = 0;
    for (size_t c = 0; c < spec.arms.size(); ++c)
      flows += spec.mp_index(static_cast<int>(c), perturbation.mp) >= 0 ? 1 : 0;
    if (flows < 2)
      throw ConfigError("a perturbation delays an MP that more than one flow runs ('" + perturbation.mp + "' is not)");
  }
  if (perturbation.early_flow < 0 || perturbation.early_flow >= static_cast<int>(spec.arms.size()) ||
      !(perturbation.lead >= 0.0))
    throw ConfigError("a perturbation needs an early flow of the scene and a non-negative lead");
  DemoSet set = empty_set(config);
  return run_demonstration(config, index, config.demonstrations, set, perturbation).outcome;
}

}  // namespace seqsync::sim
