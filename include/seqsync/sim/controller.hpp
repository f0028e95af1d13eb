// The task-space controller of one arm: damped least-squares inverse kinematics with MuJoCo's
// Jacobians, turning a hand reference into joint position targets (joint limits respected, rate-
// limited). It works on the targets (the commanded posture, a kinematic copy of the model), not on
// the measured posture, like a robot's motion controller: the scene's servos then track them.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "seqsync/sim/scene.hpp"

struct mjData_;

namespace seqsync::sim {

inline constexpr int kMaxArmJoints = 8;  // arms have at most this many joints (checked at load)

struct IkConfig {
  double damping = 0.03;            // DLS damping lambda (m): limits joint steps near singularities
  double orientation_weight = 0.3;  // m/rad: weight of the orientation error against the position error
  double max_joint_speed = 4.0;     // rad/s: rate limit of every joint target
  int iterations = 3;               // DLS iterations per control tick
  double limit_margin = 0.01;       // rad: targets stay this far inside the joint range
};

// Returns "" when valid, otherwise what is wrong.
std::string check(const IkConfig& config);

enum class IkStatus : std::uint8_t {
  ok,
  bad_reference,  // a non-finite reference: the targets are unchanged
  bad_target,     // the targets would become non-finite: they are unchanged
};
const char* to_string(IkStatus s);

class TaskSpaceController {
 public:
  // arm: index into scene->spec().arms.
  TaskSpaceController(std::shared_ptr<const SceneModel> scene, int arm, const IkConfig& config = {});
  ~TaskSpaceController();
  TaskSpaceController(TaskSpaceController&&) noexcept;
  TaskSpaceController& operator=(TaskSpaceController&&) noexcept;

  int num_joints() const { return static_cast<int>(lower_.size()); }
  const IkConfig& config() const { return config_; }

  // One control tick: `iterations` DLS steps moving the joint targets q (num_joints() values, rad,
  // updated in place) so the hand goes to `reference` (world, m) and, for 6-DOF arms, keeps the
  // arm's hand orientation. Every joint moves at most max_joint_speed * dt over the tick and stays
  // inside its range. Allocation-free.
  IkStatus track(const Eigen::Vector3d& reference, double dt, Eigen::Ref<Eigen::VectorXd> q);

  // Solves for a posture offline (no rate limit): up to `max_iterations` DLS steps from q.
  // Returns the final hand position error (m).
  double solve(const Eigen::Vector3d& target, Eigen::Ref<Eigen::VectorXd> q, int max_iterations = 500);

  // Forward kinematics of the targets: hand position (world, m) and orientation error (rad).
  Eigen::Vector3d hand_position(const Eigen::Ref<const Eigen::VectorXd>& q);
  double orientation_error(const Eigen::Ref<const Eigen::VectorXd>& q);

  const std::vector<double>& lower() const { return lower_; }  // joint range inside the margin
  const std::vector<double>& upper() const { return upper_; }

 private:
  // Forward kinematics of q into data_ (kinematics and com positions, what the Jacobian needs);
  // nothing to do when data_ already holds exactly these q (commanded_hand, then the next tick's
  // first DLS step, evaluate the same targets).
  void forward(const Eigen::Ref<const Eigen::VectorXd>& q);
  void dls_step(const Eigen::Vector3d& target, Eigen::Ref<Eigen::VectorXd> q, double max_step);

  std::shared_ptr<const SceneModel> scene_;
  int arm_ = 0;
  IkConfig config_;
  mjData_* data_ = nullptr;  // kinematic scratch copy
  std::vector<double> lower_, upper_;
  std::vector<double> jacp_, jacr_;  // 3 x nv each, MuJoCo's row-major layout
  // Fixed-capacity Eigen storage: the tick never touches the heap.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMaxArmJoints> J_;  // (3 or 6) x n
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxArmJoints, 1> forwarded_q_;     // data_'s q; empty: none
};

}  // namespace seqsync::sim
