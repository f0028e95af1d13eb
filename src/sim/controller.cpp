// Damped least-squares IK on the joint targets, one arm.
#include "seqsync/sim/controller.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "seqsync/data/error.hpp"

namespace seqsync::sim {

std::string check(const IkConfig& config) {
  if (!(config.damping > 0.0 && config.damping < 1.0)) return "IK damping must be in (0, 1)";
  if (!(config.orientation_weight >= 0.0 && config.orientation_weight <= 10.0))
    return "IK orientation weight must be in [0, 10] m/rad";
  if (!(config.max_joint_speed > 0.0 && config.max_joint_speed <= 50.0))
    return "IK joint speed must be in (0, 50] rad/s";
  if (config.iterations < 1 || config.iterations > 50) return "IK iterations must be in [1, 50]";
  if (!(config.limit_margin >= 0.0 && config.limit_margin < 0.5)) return "IK limit margin must be in [0, 0.5) rad";
  return "";
}

const char* to_string(IkStatus s) {
  switch (s) {
    case IkStatus::ok:
      return "ok";
    case IkStatus::bad_reference:
      return "bad_reference";
    case IkStatus::bad_target:
      return "bad_target";
  }
  return "?";
}

namespace {
using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxArmJoints, 1>;

bool finite(const Eigen::Ref<const Eigen::VectorXd>& v) { return v.allFinite(); }
}  // namespace

TaskSpaceController::TaskSpaceController(std::shared_ptr<const SceneModel> scene, int arm, const IkConfig& config)
    : scene_(std::move(scene)), arm_(arm), config_(config) {
  if (const std::string s = check(config_); !s.empty()) throw ConfigError(s);
  if (arm_ < 0 || arm_ >= static_cast<int>(scene_->arms().size())) throw ConfigError("no such arm");
  const mjModel* m = scene_->mujoco_model();
  data_ = mj_makeData(m);
  const auto& idx = scene_->arms()[arm_];
  const int n = static_cast<int>(idx.joints.size());
  for (int i = 0; i < n; ++i) {
    const double margin = std::min(config_.limit_margin, 0.25 * (idx.upper[i] - idx.lower[i]));
    lower_.push_back(idx.lower[i] + margin);
    upper_.push_back(idx.upper[i] - margin);
  }
  jacp_.assign(3 * m->nv, 0.0);
  jacr_.assign(3 * m->nv, 0.0);
  J_.resize(scene_->spec().arms[arm_].hold_orientation ? 6 : 3, n);
}

TaskSpaceController::~TaskSpaceController() {
  if (data_) mj_deleteData(data_);
}

TaskSpaceController::TaskSpaceController(TaskSpaceController&& o) noexcept
    : scene_(std::move(o.scene_)),
      arm_(o.arm_),
      config_(o.config_),
      data_(o.data_),
      lower_(std::move(o.lower_)),
      upper_(std::move(o.upper_)),
      jacp_(std::move(o.jacp_)),
      jacr_(std::move(o.jacr_)),
      J_(o.J_),
      forwarded_q_(o.forwarded_q_) {
  o.data_ = nullptr;
}

TaskSpaceController& TaskSpaceController::operator=(TaskSpaceController&& o) noexcept {
  if (this != &o) {
    if (data_) mj_deleteData(data_);
    scene_ = std::move(o.scene_);
    arm_ = o.arm_;
    config_ = o.config_;
    data_ = o.data_;
    o.data_ = nullptr;
    lower_ = std::move(o.lower_);
    upper_ = std::move(o.upper_);
    jacp_ = std::move(o.jacp_);
    jacr_ = std::move(o.jacr_);
    J_ = o.J_;
    forwarded_q_ = o.forwarded_q_;
  }
  return *this;
}

void TaskSpaceController::forward(const Eigen::Ref<const Eigen::VectorXd>& q) {
  // Bitwise equal targets give bitwise equal kinematics: skipping them changes no result.
  if (forwarded_q_.size() == q.size() &&
      std::memcmp(forwarded_q_.data(), q.data(), sizeof(double) * static_cast<size_t>(q.size())) == 0)
    return;
  const mjModel* m = scene_->mujoco_model();
  const auto& idx = scene_->arms()[arm_];
  for (int i = 0; i < num_joints(); ++i) data_->qpos[idx.qpos[i]] = q[i];
  mj_kinematics(m, data_);
  mj_comPos(m, data_);
  forwarded_q_ = q;
}

namespace {
// Orientation error (world frame, rad): the rotation vector taking R to Rd, for small errors
// 0.5 * sum_k R_k x Rd_k over the axes.
Eigen::Vector3d rotation_error(const double* xmat, const Eigen::Matrix3d& Rd) {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(xmat);
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) e += R.col(k).cross(Rd.col(k));
  return 0.5 * e;
}
}  // namespace

void TaskSpaceController::dls_step(const Eigen::Vector3d& target, Eigen::Ref<Eigen::VectorXd> q, double max_step) {
  const mjModel* m = scene_->mujoco_model();
  const auto& idx = scene_->arms()[arm_];
  const ArmSpec& spec = scene_->spec().arms[arm_];
  const int n = num_joints();
  forward(q);
  const int site = idx.site;
  const int rows = static_cast<int>(J_.rows());
  TaskVector e(rows);
  for (int k = 0; k < 3; ++k) e[k] = target[k] - data_->site_xpos[3 * site + k];
  mj_jacSite(m, data_, jacp_.data(), jacr_.data(), site);
  const double w = config_.orientation_weight;
  for (int i = 0; i < n; ++i) {
    const int dof = idx.dofs[i];
    for (int r = 0; r < 3; ++r) {
      J_(r, i) = jacp_[r * m->nv + dof];
      if (rows == 6) J_(3 + r, i) = w * jacr_[r * m->nv + dof];
    }
  }
  if (rows == 6) e.tail<3>() = w * rotation_error(data_->site_xmat + 9 * site, spec.hand_orientation);
  TaskMatrix JJt = J_ * J_.transpose();
  JJt.diagonal().array() += config_.damping * config_.damping;
  const Eigen::LLT<TaskMatrix> llt(JJt);
  const TaskVector y = llt.solve(e);
  JointVector dq = JointVector::Zero(n);
  dq.noalias() += J_.transpose() * y;
  const double largest = dq.cwiseAbs().maxCoeff();
  if (largest > max_step) dq *= max_step / largest;
  for (int i = 0; i < n; ++i) q[i] = std::clamp(q[i] + dq[i], lower_[i], upper_[i]);
}

IkStatus TaskSpaceController::track(const Eigen::Vector3d& reference, double dt, Eigen::Ref<Eigen::VectorXd> q) {
  if (!reference.allFinite()) return IkStatus::bad_reference;
  const int n = num_joints();
  JointVector q0 = q;
  if (!q0.allFinite()) return IkStatus::bad_target;
  const double budget = config_.max_joint_speed * dt;
  for (int it = 0; it < config_.iterations; ++it) {
    dls_step(reference, q, budget);
    // Rate limit over the whole tick, joint by joint.
    for (int i = 0; i < n; ++i) q[i] = std::clamp(q[i], q0[i] - budget, q0[i] + budget);
  }
  if (!finite(q)) {
    q = q0;
    return IkStatus::bad_target;
  }
  return IkStatus::ok;
}

double TaskSpaceController::solve(const Eigen::Vector3d& target, Eigen::Ref<Eigen::VectorXd> q, int max_iterations) {
  for (int it = 0; it < max_iterations; ++it) {
    dls_step(target, q, 0.2);
    if ((hand_position(q) - target).norm() < 1e-6 && orientation_error(q) < 1e-5) break;
  }
  return (hand_position(q) - target).norm();
}

Eigen::Vector3d TaskSpaceController::hand_position(const Eigen::Ref<const Eigen::VectorXd>& q) {
  forward(q);
  const int site = scene_->arms()[arm_].site;
  return Eigen::Vector3d(data_->site_xpos[3 * site], data_->site_xpos[3 * site + 1], data_->site_xpos[3 * site + 2]);
}

double TaskSpaceController::orientation_error(const Eigen::Ref<const Eigen::VectorXd>& q) {
  const ArmSpec& spec = scene_->spec().arms[arm_];
  if (!spec.hold_orientation) return 0.0;
  forward(q);
  const int site = scene_->arms()[arm_].site;
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(data_->site_xmat + 9 * site);
  const double c = std::clamp(((spec.hand_orientation.transpose() * R).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

}  // namespace seqsync::sim
