// The simulation loop: MPs -> references -> IK -> servo targets -> MuJoCo steps -> outcome.
#include "seqsync/sim/simulation.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include "seqsync/data/error.hpp"

namespace seqsync::sim {

std::string check(const SimConfig& config, double physics_timestep) {
  if (!(config.control_rate_hz >= 1.0 && config.control_rate_hz <= 1.0 / physics_timestep + 1e-9))
    return "control rate must be in [1, " + std::to_string(static_cast<int>(std::lround(1.0 / physics_timestep))) +
           "] Hz";
  const double steps = 1.0 / (config.control_rate_hz * physics_timestep);
  if (std::abs(steps - std::round(steps)) > 1e-6)
    return "control period must be a whole number of physics steps (" + std::to_string(physics_timestep) + " s)";
  if (std::string s = check(config.attractor); !s.empty()) return s;
  if (std::string s = check(config.ik); !s.empty()) return s;
  for (const Eigen::Vector3d& o : config.object_offsets)
    if (!o.allFinite() || o.norm() > 0.1) return "object offsets must be finite and below 0.1 m";
  if (!(config.timeout >= 0.0 && config.timeout <= 3600.0)) return "timeout must be in [0, 3600] s (0: the scene's)";
  return "";
}

const char* to_string(SimStatus s) {
  switch (s) {
    case SimStatus::ok:
      return "ok";
    case SimStatus::bad_flow:
      return "bad_flow";
    case SimStatus::bad_primitive:
      return "bad_primitive";
    case SimStatus::bad_target:
      return "bad_target";
    case SimStatus::physics_warning:
      return "physics_warning";
    case SimStatus::stopped:
      return "stopped";
  }
  return "?";
}

namespace {

Eigen::Vector3d vec3(const double* p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

const char* warning_name(int w) {
  switch (w) {
    case mjWARN_INERTIA:
      return "near-singular inertia matrix";
    case mjWARN_CONTACTFULL:
      return "contact buffer full";
    case mjWARN_CNSTRFULL:
      return "constraint buffer full";
    case mjWARN_BADQPOS:
      return "bad number (NaN, Inf or huge) in qpos";
    case mjWARN_BADQVEL:
      return "bad number (NaN, Inf or huge) in qvel";
    case mjWARN_BADQACC:
      return "bad number (NaN, Inf or huge) in qacc: the simulation became unstable";
    case mjWARN_BADCTRL:
      return "bad number (NaN, Inf or huge) in ctrl";
    default:
      return "warning";
  }
}

}  // namespace

Simulation::Simulation(std::shared_ptr<const SceneModel> scene, const SimConfig& config)
    : scene_(std::move(scene)), config_(config) {
  const mjModel* m = scene_->mujoco_model();
  if (const std::string s = check(config_, m->opt.timestep); !s.empty()) throw ConfigError(s);
  const SceneSpec& spec = scene_->spec();
  if (config_.object_offsets.size() > spec.objects.size()) throw ConfigError("more object offsets than objects");
  task_ = scene_task(spec, config_.control_rate_hz);
  data_ = mj_makeData(m);
  warning_counts_.assign(mjNWARNING, 0);
  for (const ArmSpec& arm : spec.arms) max_mps_ = std::max(max_mps_, static_cast<int>(arm.mps.size()));
  started_.assign(spec.arms.size() * static_cast<size_t>(max_mps_), -1.0);
  active_.assign(spec.arms.size(), -1);
  order_broken_.assign(spec.arms.size(), 0);
  object_start_.assign(spec.objects.size(), Eigen::Vector3d::Zero());
  outcome_state_.reset(spec.conditions);
  reset(config_);
}

Simulation::~Simulation() {
  if (data_) mj_deleteData(data_);
}

const mjModel_* Simulation::mujoco_model() const { return scene_->mujoco_model(); }

double Simulation::time() const { return data_->time; }

void Simulation::reset(const SimConfig& config) {
  const mjModel* m = scene_->mujoco_model();
  if (const std::string s = check(config, m->opt.timestep); !s.empty()) throw ConfigError(s);
  if (config.object_offsets.size() > scene_->spec().objects.size())
    throw ConfigError("more object offsets than objects");
  const bool new_ik = flows_.empty() || config.ik.damping != config_.ik.damping ||
                      config.ik.orientation_weight != config_.ik.orientation_weight ||
                      config.ik.max_joint_speed != config_.ik.max_joint_speed ||
                      config.ik.iterations != config_.ik.iterations ||
                      config.ik.limit_margin != config_.ik.limit_margin;
  config_ = config;
  task_.rate_hz = config_.control_rate_hz;
  if (new_ik) {
    flows_.clear();
    start_postures_.clear();
    for (int a = 0; a < static_cast<int>(scene_->arms().size()); ++a) {
      Flow f{TaskSpaceController(scene_, a, config_.ik), {}, {}, {}};
      const ArmSpec& spec = scene_->spec().arms[a];
      Eigen::VectorXd q = spec.home;
      const double err = f.controller.solve(spec.start, q, 2000);
      if (err > 1e-4)
        throw InputError(scene_->file().string(), 0, "the start position of '" + spec.flow + "' is out of reach");
      start_postures_.push_back(q);
      flows_.push_back(std::move(f));
    }
  }
  reset();
}

void Simulation::reset() {
  const mjModel* m = scene_->mujoco_model();
  mjData* d = data_;
  mj_resetData(m, d);
  steps_per_tick_ = static_cast<int>(std::lround(1.0 / (config_.control_rate_hz * m->opt.timestep)));
  for (int a = 0; a < num_flows(); ++a) {
    Flow& f = flows_[a];
    const auto& idx = scene_->arms()[a];
    f.q_target = start_postures_[a];
    for (int i = 0; i < f.controller.num_joints(); ++i) {
      d->qpos[idx.qpos[i]] = f.q_target[i];
      d->ctrl[idx.actuators[i]] = f.q_target[i];
    }
    f.mp = MovementPrimitive{};
    f.mp_index = -1;
    f.order_pos = -1;
    f.has_mp = false;
    f.joint_mode = false;
    f.held = false;
    f.grip = false;
    if (idx.gripper >= 0) d->ctrl[idx.gripper] = scene_->spec().arms[a].grip_open;
    active_[a] = -1;
    order_broken_[a] = 0;
  }
  std::fill(started_.begin(), started_.end(), -1.0);
  for (size_t o = 0; o < config_.object_offsets.size(); ++o) {
    const int q = scene_->objects()[o].qpos;
    for (int k = 0; k < 3; ++k) d->qpos[q + k] = m->qpos0[q + k] + config_.object_offsets[o][k];
  }
  mj_forward(m, d);
  for (size_t o = 0; o < object_start_.size(); ++o) object_start_[o] = object_position(static_cast<int>(o));
  for (int a = 0; a < num_flows(); ++a) {
    flows_[a].attractor.reset(hand_position(a));
    flows_[a].goal = flows_[a].attractor.x;
  }
  for (int w = 0; w < mjNWARNING; ++w) warning_counts_[w] = d->warning[w].number;
  ticks_ = 0;
  stopped_ = false;
  error_.clear();
  outcome_ = Outcome{};
  outcome_state_.reset(scene_->spec().conditions);
}

bool Simulation::features(double* out, int size) const {
  if (size != static_cast<int>(task_.features.size())) return false;
  int k = 0;
  for (int a = 0; a < num_flows(); ++a) {
    const double* p = data_->site_xpos + 3 * scene_->arms()[a].site;
    for (int i = 0; i < 3; ++i) out[k++] = p[i];
    // The grip command, not a measurement: what the demonstrator (or the model) decided.
    if (scene_->arms()[a].gripper >= 0) out[k++] = flows_[a].grip ? 1.0 : 0.0;
  }
  const SceneSpec& spec = scene_->spec();
  for (size_t o = 0; o < spec.objects.size(); ++o) {
    const int body = scene_->objects()[o].body;
    for (int i = 0; i < 3; ++i) out[k++] = data_->xpos[3 * body + i];
    if (spec.objects[o].orientation)
      for (int i = 0; i < 4; ++i) out[k++] = data_->xquat[4 * body + i];
  }
  for (const ContactSpec& c : spec.contacts) out[k++] = touching(c.a, c.b) ? 1.0 : 0.0;
  return true;
}

Eigen::VectorXd Simulation::features() const {
  Eigen::VectorXd f(static_cast<Eigen::Index>(task_.features.size()));
  features(f.data(), static_cast<int>(f.size()));
  return f;
}

SimStatus Simulation::set_primitive(int flow, const MovementPrimitive& mp) {
  if (stopped_) return SimStatus::stopped;
  if (flow < 0 || flow >= num_flows()) return SimStatus::bad_flow;
  if (!mp.goal.allFinite() || !std::isfinite(mp.omega) || !std::isfinite(mp.max_speed) || mp.omega < 0.0 ||
      mp.max_speed < 0.0)
    return SimStatus::bad_primitive;
  const SceneSpec& spec = scene_->spec();
  Eigen::Vector3d goal;
  if (mp.frame == kWorldFrame) {
    goal = mp.goal;
  } else {
    const int o = spec.object_index(mp.frame);
    if (o < 0) return SimStatus::bad_primitive;
    goal = object_position(o) + mp.goal;
  }
  Flow& f = flows_[flow];
  f.mp = mp;
  f.goal = goal;
  f.has_mp = true;
  f.grip = mp.grip && scene_->arms()[flow].gripper >= 0;
  const int index = spec.mp_index(flow, mp.name);
  if (index != f.mp_index) {
    f.mp_index = index;
    active_[flow] = index;
    if (index >= 0 && started_[static_cast<size_t>(flow * max_mps_ + index)] < 0.0)
      started_[static_cast<size_t>(flow * max_mps_ + index)] = time();
    const auto& order = spec.order[static_cast<size_t>(flow)];
    if (f.order_pos + 1 < static_cast<int>(order.size()) && index == order[static_cast<size_t>(f.order_pos + 1)]) {
      ++f.order_pos;
    } else {
      order_broken_[flow] = 1;
    }
  }
  if (f.joint_mode) {
    // Leaving joint mode: the reference starts from where the commanded hand is.
    f.attractor.reset(f.controller.hand_position(f.q_target));
    f.joint_mode = false;
  }
  return SimStatus::ok;
}

SimStatus Simulation::set_held(int flow, bool held) {
  if (stopped_) return SimStatus::stopped;
  if (flow < 0 || flow >= num_flows()) return SimStatus::bad_flow;
  Flow& f = flows_[flow];
  if (held && !f.held) f.attractor.reset(f.attractor.x);  // stops where it is, at rest
  f.held = held;
  return SimStatus::ok;
}

SimStatus Simulation::command_joints(int flow, const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (stopped_) return SimStatus::stopped;
  if (flow < 0 || flow >= num_flows()) return SimStatus::bad_flow;
  Flow& f = flows_[flow];
  if (q.size() != f.controller.num_joints()) return SimStatus::bad_target;
  if (!q.allFinite()) {
    char msg[96];
    std::snprintf(msg, sizeof(msg), "non-finite joint target commanded to flow '%s'", task_.flows[flow].name.c_str());
    return stop(SimStatus::bad_target, msg);
  }
  f.q_target = q;
  f.joint_mode = true;
  return SimStatus::ok;
}

SimStatus Simulation::stop(SimStatus s, const std::string& why) {
  stopped_ = true;
  error_ = why;
  if (!outcome_.decided()) {
    outcome_.status = OutcomeStatus::failure;
    outcome_.reason = kSimError;
    outcome_.time = time();
    outcome_.detail = why;
  }
  return s;
}

bool Simulation::physics_step() {
  const mjModel* m = scene_->mujoco_model();
  mjData* d = data_;
  mj_step1(m, d);
  if (config_.gravity_compensation) {
    // The arms' controllers cancel their own gravity and velocity-product torques (as the real
    // WAM and SCHUNK controllers do); the objects' weights are not compensated.
    for (const auto& arm : scene_->arms())
      for (int dof : arm.dofs) d->qfrc_applied[dof] = d->qfrc_bias[dof];
  }
  mj_step2(m, d);
  for (int w = 0; w < mjNWARNING; ++w) {
    if (w == mjWARN_VGEOMFULL) continue;  // rendering only
    if (d->warning[w].number > warning_counts_[w]) {
      char msg[256];
      std::snprintf(msg, sizeof(msg), "MuJoCo: %s (index %d) at t = %.3f s", warning_name(w), d->warning[w].lastinfo,
                    d->time);
      warning_counts_[w] = d->warning[w].number;
      stop(SimStatus::physics_warning, msg);
      return false;
    }
  }
  return true;
}

SimStatus Simulation::control_tick() {
  if (stopped_) return SimStatus::stopped;
  const double dt = control_period();
  mjData* d = data_;
  for (int a = 0; a < num_flows(); ++a) {
    Flow& f = flows_[a];
    if (!f.joint_mode) {
      if (f.has_mp && !f.held) {
        const double omega = f.mp.omega > 0.0 ? f.mp.omega : config_.attractor.omega;
        const double vmax = f.mp.max_speed > 0.0 ? f.mp.max_speed : config_.attractor.max_speed;
        f.attractor.advance(f.goal, dt, omega, vmax, config_.attractor.substep);
      }
      const IkStatus s = f.controller.track(f.attractor.x, dt, f.q_target);
      if (s != IkStatus::ok) {
        char msg[128];
        std::snprintf(msg, sizeof(msg), "the controller of flow '%s' produced a non-finite joint target (%s)",
                      task_.flows[a].name.c_str(), to_string(s));
        return stop(SimStatus::bad_target, msg);
      }
    }
    const auto& idx = scene_->arms()[a];
    for (int i = 0; i < f.controller.num_joints(); ++i) d->ctrl[idx.actuators[i]] = f.q_target[i];
    if (idx.gripper >= 0) {
      const ArmSpec& arm = scene_->spec().arms[a];
      d->ctrl[idx.gripper] = f.grip ? arm.grip_closed : arm.grip_open;
    }
  }
  if (const SimStatus s = physics_tick(); s != SimStatus::ok) return s;
  ++ticks_;
  observe();
  return SimStatus::ok;
}

SimStatus Simulation::physics_tick() {
  if (stopped_) return SimStatus::stopped;
  try {
    for (int s = 0; s < steps_per_tick_; ++s)
      if (!physics_step()) return SimStatus::physics_warning;
  } catch (const std::exception& e) {
    // A fatal MuJoCo error (its error handler throws, see install_mujoco_handlers).
    return stop(SimStatus::physics_warning, e.what());
  }
  return SimStatus::ok;
}

ConditionInputs Simulation::condition_inputs() const {
  ConditionInputs in;
  in.sim = this;
  in.flows = num_flows();
  in.active = active_.data();
  in.started = started_.data();
  in.max_mps = max_mps_;
  in.order_broken = order_broken_.data();
  in.t = time();
  return in;
}

bool Simulation::touching(int a, int b) const {
  const auto& member = scene_->geom_membership();
  const std::uint64_t A = std::uint64_t{1} << a, B = std::uint64_t{1} << b;
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    const std::uint64_t g1 = member[static_cast<size_t>(c.geom1)], g2 = member[static_cast<size_t>(c.geom2)];
    if (((g1 & A) && (g2 & B)) || ((g1 & B) && (g2 & A))) return true;
  }
  return false;
}

void Simulation::observe() {
  if (outcome_.decided()) return;
  const SceneSpec& spec = scene_->spec();
  const ConditionInputs in = condition_inputs();
  for (const OutcomeRule& rule : spec.outcome) {
    if (!outcome_state_.evaluate(spec.conditions, rule.when, in)) continue;
    outcome_.status = rule.success ? OutcomeStatus::success : OutcomeStatus::failure;
    outcome_.reason = rule.reason;
    outcome_.time = in.t;
    outcome_.detail = rule.detail;
    return;
  }
  if (in.t >= timeout() - 1e-9) {
    char detail[96];
    std::snprintf(detail, sizeof(detail), "the task was not finished within %.1f s", timeout());
    outcome_.status = OutcomeStatus::failure;
    outcome_.reason = kTimeout;
    outcome_.time = in.t;
    outcome_.detail = detail;
  }
}

const MovementPrimitive* Simulation::active_primitive(int flow) const {
  return flows_[flow].has_mp ? &flows_[flow].mp : nullptr;
}

Eigen::Vector3d Simulation::goal(int flow) const { return flows_[flow].goal; }

Eigen::Vector3d Simulation::hand_position(int flow) const {
  return vec3(data_->site_xpos + 3 * scene_->arms()[flow].site);
}

Eigen::Vector3d Simulation::hand_velocity(int flow) const {
  double v[6];
  mj_objectVelocity(scene_->mujoco_model(), data_, mjOBJ_SITE, scene_->arms()[flow].site, v, 0);
  return vec3(v + 3);
}

Eigen::Vector3d Simulation::commanded_hand(int flow) const {
  // The controller's kinematic copy is scratch space: evaluating it does not change the state.
  auto& controller = const_cast<TaskSpaceController&>(flows_[flow].controller);
  return controller.hand_position(flows_[flow].q_target);
}

Eigen::VectorXd Simulation::joint_positions(int flow) const {
  const auto& idx = scene_->arms()[flow];
  Eigen::VectorXd q(static_cast<Eigen::Index>(idx.qpos.size()));
  for (int i = 0; i < q.size(); ++i) q[i] = data_->qpos[idx.qpos[i]];
  return q;
}

Eigen::Vector3d Simulation::object_position(int object) const {
  return vec3(data_->xpos + 3 * scene_->objects()[object].body);
}

Eigen::Vector3d Simulation::object_velocity(int object) const {
  return vec3(data_->qvel + scene_->objects()[object].dof);
}

Eigen::Vector3d Simulation::object_angular_velocity(int object) const {
  return vec3(data_->qvel + scene_->objects()[object].dof + 3);
}

bool Simulation::settled(int flow, double tol, double hand_speed) const {
  return flows_[flow].attractor.converged(flows_[flow].goal, tol) && hand_velocity(flow).norm() < hand_speed;
}

}  // namespace seqsync::sim
