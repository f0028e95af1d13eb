#include "seqsync/sim/controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "seqsync/sim/simulation.hpp"
#include "seqsync/sim/teacher.hpp"

namespace seqsync::sim {
namespace {

class ControllerTest : public testing::TestWithParam<std::string> {};

// The scene's MPs per flow.
std::vector<std::vector<MovementPrimitive>> scripted_mps(const SceneModel& scene) {
  std::vector<std::vector<MovementPrimitive>> out;
  for (const auto& arm : scene.spec().arms) out.push_back(arm.mps);
  return out;
}

// The measured joint positions stay inside the model's ranges (servo overshoot included).
double limit_violation(const SceneModel& scene, int flow, const Eigen::VectorXd& q) {
  double worst = 0.0;
  for (int i = 0; i < q.size(); ++i) {
    worst = std::max(worst, scene.arms()[flow].lower[i] - q[i]);
    worst = std::max(worst, q[i] - scene.arms()[flow].upper[i]);
  }
  return worst;
}

TEST_P(ControllerTest, PhysicalHandReachesReachableGoalsWithin5mm) {
  // Goals a little off the teacher's, reached in the task's order from the
  // previous goal (as the MPs are used); the measured hand is compared, after the servos settle.
  const auto scene = load_scene(GetParam());
  Simulation sim(scene);
  const auto plan = scripted_mps(*scene);
  std::mt19937 rng(17);
  // Up to 3 cm off for the 0.9 m box arms, 1.5 cm for the 0.25 m humanoid arms.
  const double offset = GetParam() == "box" ? 0.03 : 0.015;
  std::uniform_real_distribution<double> u(-offset, offset);
  double worst_error = 0.0;
  for (int round = 0; round < 3; ++round) {
    sim.reset();
    for (int flow = 0; flow < sim.num_flows(); ++flow) {
      for (const auto& scripted : plan[flow]) {
        if (GetParam() == "box" && (scripted.frame != kWorldFrame || scripted.goal.z() < 0.9)) continue;
        MovementPrimitive mp = scripted;
        mp.goal += Eigen::Vector3d(u(rng), u(rng), u(rng));
        ASSERT_EQ(sim.set_primitive(flow, mp), SimStatus::ok);
        double violation = 0.0;
        for (int k = 0; k < 250; ++k) {
          ASSERT_EQ(sim.control_tick(), SimStatus::ok) << sim.error();
          violation = std::max(violation, limit_violation(*scene, flow, sim.joint_positions(flow)));
        }
        const double error = (sim.hand_position(flow) - mp.goal).norm();
        worst_error = std::max(worst_error, error);
        EXPECT_LT(error, 0.005) << scene->spec().arms[flow].flow << " " << mp.name << " " << mp.goal.transpose();
        EXPECT_LT(violation, 1e-3);
      }
    }
  }
  RecordProperty("worst_error_mm", std::to_string(1000.0 * worst_error));
}

TEST_P(ControllerTest, SolveIsConfirmedByForwardKinematics) {
  // solve() uses MuJoCo's Jacobians; the check uses only its forward kinematics. Goals are the
  // hand positions of random postures (reachable by construction; the box arms' postures keep
  // the held hand orientation), solved from a nearby posture.
  const auto scene = load_scene(GetParam());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int arm = 0; arm < static_cast<int>(scene->arms().size()); ++arm) {
    TaskSpaceController c(scene, arm);
    const auto& spec = scene->spec().arms[arm];
    for (int trial = 0; trial < 10; ++trial) {
      Eigen::VectorXd truth = spec.home;
      if (spec.hold_orientation) {
        // A posture with the held orientation: solve for a point near the start.
        const Eigen::Vector3d p = spec.start + 0.15 * Eigen::Vector3d(u(rng), u(rng), u(rng));
        c.solve(p, truth, 3000);
        if (c.orientation_error(truth) > 1e-4) continue;  // that point is not reachable in orientation
      } else {
        for (int i = 0; i < truth.size(); ++i)
          truth[i] = std::clamp(truth[i] + 0.6 * u(rng), c.lower()[i], c.upper()[i]);
      }
      const Eigen::Vector3d goal = c.hand_position(truth);
      Eigen::VectorXd q = truth;
      for (int i = 0; i < q.size(); ++i) q[i] = std::clamp(q[i] + 0.15 * u(rng), c.lower()[i], c.upper()[i]);
      const double err = c.solve(goal, q, 2000);
      EXPECT_LT(err, 1e-4) << spec.flow << " trial " << trial;
      EXPECT_LT((c.hand_position(q) - goal).norm(), 1e-4);
      EXPECT_LT(c.orientation_error(q), 1e-3);
      for (int i = 0; i < q.size(); ++i) {
        EXPECT_GE(q[i], c.lower()[i]);
        EXPECT_LE(q[i], c.upper()[i]);
      }
    }
  }
}

TEST_P(ControllerTest, UnreachableGoalsKeepTheJointsInsideTheirLimits) {
  const auto scene = load_scene(GetParam());
  for (int arm = 0; arm < static_cast<int>(scene->arms().size()); ++arm) {
    TaskSpaceController c(scene, arm);
    const auto& spec = scene->spec().arms[arm];
    for (const Eigen::Vector3d& far :
         {Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(0, -3, 1), Eigen::Vector3d(0, 0, -2)}) {
      Eigen::VectorXd q = spec.home;
      const double start_error = (c.hand_position(q) - far).norm();
      for (int k = 0; k < 400; ++k) ASSERT_EQ(c.track(far, 0.01, q), IkStatus::ok);
      for (int i = 0; i < q.size(); ++i) {
        EXPECT_GE(q[i], c.lower()[i]);
        EXPECT_LE(q[i], c.upper()[i]);
      }
      EXPECT_LT((c.hand_position(q) - far).norm(), start_error);  // it still got closer
    }
  }
}

TEST_P(ControllerTest, JointTargetsAreRateLimited) {
  const auto scene = load_scene(GetParam());
  TaskSpaceController c(scene, 0);
  Eigen::VectorXd q = scene->spec().arms[0].home;
  const double dt = 0.01;
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd before = q;
    ASSERT_EQ(c.track(Eigen::Vector3d(0.0, 0.3, 1.2), dt, q), IkStatus::ok);
    EXPECT_LE((q - before).cwiseAbs().maxCoeff(), c.config().max_joint_speed * dt + 1e-12);
  }
}

TEST_P(ControllerTest, NonFiniteReferencesAreRejected) {
  const auto scene = load_scene(GetParam());
  TaskSpaceController c(scene, 1);
  Eigen::VectorXd q = scene->spec().arms[1].home;
  const Eigen::VectorXd before = q;
  EXPECT_EQ(c.track(Eigen::Vector3d(0, std::nan(""), 0), 0.01, q), IkStatus::bad_reference);
  EXPECT_EQ(c.track(Eigen::Vector3d(0, INFINITY, 0), 0.01, q), IkStatus::bad_reference);
  EXPECT_EQ(q, before);
  q[0] = std::nan("");
  EXPECT_EQ(c.track(Eigen::Vector3d(0, 0, 1), 0.01, q), IkStatus::bad_target);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ControllerTest, testing::Values("box", "simple"),
                         [](const testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(IkConfig, IsChecked) {
  IkConfig c;
  EXPECT_EQ(check(c), "");
  c.damping = 0.0;
  EXPECT_NE(check(c), "");
  c = IkConfig{};
  c.iterations = 0;
  EXPECT_NE(check(c), "");
  c = IkConfig{};
  c.max_joint_speed = -1.0;
  EXPECT_NE(check(c), "");
}

}  // namespace
}  // namespace seqsync::sim
