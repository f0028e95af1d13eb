#include "seqsync/sim/simulation.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>

#include "../../bench/malloc_counter.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/sim/teacher.hpp"
#include "sim_test_util.hpp"

namespace seqsync::sim {
namespace {

MovementPrimitive mp(const std::string& name, const Eigen::Vector3d& goal, const std::string& frame = kWorldFrame) {
  MovementPrimitive p;
  p.name = name;
  p.goal = goal;
  p.frame = frame;
  return p;
}

TEST(Simulation, FeaturesFollowTheTaskOrder) {
  const auto scene = load_scene("box");
  Simulation sim(scene);
  const Eigen::VectorXd f = sim.features();
  ASSERT_EQ(f.size(), 11);
  EXPECT_LT((f.segment<3>(0) - scene->spec().arms[0].start).norm(), 1e-6);
  EXPECT_LT((f.segment<3>(3) - scene->spec().arms[1].start).norm(), 1e-6);
  EXPECT_LT((f.segment<3>(6) - Eigen::Vector3d(0.0, -0.02, 0.80)).norm(), 1e-6);
  EXPECT_EQ(f[9], 0.0);
  EXPECT_EQ(f[10], 0.0);
  double small[3];
  EXPECT_FALSE(sim.features(small, 3));
  EXPECT_EQ(sim.task().features, scene_task(scene->spec(), 100.0).features);
}

// The grip feature is the active MP's command (0/1); the gripper's actuator gets its closed value.
TEST(Simulation, GripFollowsTheActiveMp) {
  const auto scene = load_scene("handover");
  Simulation sim(scene);
  const int grip = sim.task().feature_index("giver.grip");
  ASSERT_EQ(grip, 3);
  const int actuator = scene->arms()[0].gripper;
  EXPECT_EQ(sim.features()[grip], 0.0);
  const ArmSpec& giver = scene->spec().arms[0];
  ASSERT_EQ(giver.mps[2].name, "Grasp");
  ASSERT_EQ(sim.set_primitive(0, giver.mps[2]), SimStatus::ok);
  EXPECT_EQ(sim.features()[grip], 1.0);  // on the tick the MP starts, like its label
  EXPECT_TRUE(sim.grip(0));
  ASSERT_EQ(sim.control_tick(), SimStatus::ok);
  EXPECT_EQ(sim.mujoco_data()->ctrl[actuator], giver.grip_closed);
  EXPECT_EQ(sim.features()[sim.task().feature_index("receiver.grip")], 0.0);
  ASSERT_EQ(sim.set_primitive(0, giver.mps[4]), SimStatus::ok);  // Release
  ASSERT_EQ(sim.control_tick(), SimStatus::ok);
  EXPECT_EQ(sim.features()[grip], 0.0);
  EXPECT_EQ(sim.mujoco_data()->ctrl[actuator], giver.grip_open);
  sim.reset();
  EXPECT_FALSE(sim.grip(0));
  // A flow without a gripper ignores an MP's grip.
  Simulation box(load_scene("box"));
  MovementPrimitive mp = box.scene().spec().arms[0].mps[0];
  mp.grip = true;
  ASSERT_EQ(box.set_primitive(0, mp), SimStatus::ok);
  EXPECT_FALSE(box.grip(0));
}

TEST(Simulation, ArmsHoldStillWithoutPrimitives) {
  // Gravity compensation and the servos keep the start posture.
  for (const char* kind : {"box", "simple", "handover"}) {
    Simulation sim(load_scene(kind));
    const Eigen::VectorXd start = sim.features();
    for (int k = 0; k < 200; ++k) ASSERT_EQ(sim.control_tick(), SimStatus::ok);
    EXPECT_LT((sim.features() - start).cwiseAbs().maxCoeff(), 1e-3) << kind;
    EXPECT_NEAR(sim.time(), 2.0, 1e-9);
    EXPECT_EQ(sim.ticks(), 200);
  }
}

TEST(Simulation, BoxFrameGoalsAreRelativeToTheBoxAtActivation) {
  SimConfig config;
  config.object_offsets = {Eigen::Vector3d(0.01, -0.01, 0.0)};
  Simulation sim(load_scene("box"), config);
  const Eigen::Vector3d box = sim.object_position(0);
  EXPECT_EQ(sim.object_start(0), box);
  EXPECT_LT((box - Eigen::Vector3d(0.01, -0.03, 0.80)).norm(), 1e-6);
  ASSERT_EQ(sim.set_primitive(0, mp("Init", {0.0, -0.13, 0.0}, "box")), SimStatus::ok);
  EXPECT_LT((sim.goal(0) - (box + Eigen::Vector3d(0.0, -0.13, 0.0))).norm(), 1e-12);
  for (int k = 0; k < 200; ++k) ASSERT_EQ(sim.control_tick(), SimStatus::ok);
  EXPECT_LT((sim.hand_position(0) - sim.goal(0)).norm(), 0.005);
  EXPECT_TRUE(sim.settled(0));
  EXPECT_EQ(sim.active_primitive(0)->name, "Init");
  EXPECT_EQ(sim.active_primitive(1), nullptr);
}

TEST(Simulation, BadPrimitivesAreRejectedAndTheFlowKeepsItsMp) {
  Simulation sim(load_scene("simple"));
  ASSERT_EQ(sim.set_primitive(0, mp("Init", {0.03, 0.13, 0.19})), SimStatus::ok);
  EXPECT_EQ(sim.set_primitive(0, mp("Bad", {std::nan(""), 0, 0})), SimStatus::bad_primitive);
  EXPECT_EQ(sim.set_primitive(0, mp("Bad", {0, 0, 0}, "box")), SimStatus::bad_primitive);  // no box here
  EXPECT_EQ(sim.set_primitive(0, mp("Bad", {0, 0, 0}, "table")), SimStatus::bad_primitive);
  MovementPrimitive fast = mp("Bad", {0, 0, 0});
  fast.max_speed = -1.0;
  EXPECT_EQ(sim.set_primitive(0, fast), SimStatus::bad_primitive);
  EXPECT_EQ(sim.set_primitive(2, mp("Init", {0, 0, 0})), SimStatus::bad_flow);
  EXPECT_EQ(sim.active_primitive(0)->name, "Init");
  EXPECT_EQ(sim.control_tick(), SimStatus::ok);
}

TEST(Simulation, NonFiniteJointTargetsStopTheSimulation) {
  Simulation sim(load_scene("box"));
  Eigen::VectorXd q = sim.joint_targets(1);
  q[2] = std::nan("");
  EXPECT_EQ(sim.command_joints(1, q), SimStatus::bad_target);
  EXPECT_NE(sim.error().find("schunk"), std::string::npos) << sim.error();
  EXPECT_EQ(sim.control_tick(), SimStatus::stopped);
  EXPECT_EQ(sim.outcome().reason, kSimError);
  sim.reset();
  EXPECT_EQ(sim.control_tick(), SimStatus::ok);
  EXPECT_EQ(sim.command_joints(0, Eigen::VectorXd::Zero(3)), SimStatus::bad_target);  // wrong size
}

TEST(Simulation, JointCommandsAreTracked) {
  Simulation sim(load_scene("simple"));
  Eigen::VectorXd q(3);
  q << -0.8, 0.3, -0.5;
  ASSERT_EQ(sim.command_joints(0, q), SimStatus::ok);
  for (int k = 0; k < 200; ++k) ASSERT_EQ(sim.control_tick(), SimStatus::ok);
  EXPECT_LT((sim.joint_positions(0) - q).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LT((sim.commanded_hand(0) - sim.hand_position(0)).norm(), 1e-3);
}

TEST(Simulation, MujocoWarningsStopWithAClearErrorAndNoLogFile) {
  // MuJoCo resets an unstable state silently; the simulation must stop instead. Its log file
  // must not appear in the working directory.
  test::ScratchDir dir;
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  Simulation sim(load_scene("box"));
  ASSERT_EQ(sim.control_tick(), SimStatus::ok);
  mjData* d = sim.mujoco_data();
  d->qvel[sim.scene().objects()[0].dof] = std::nan("");
  EXPECT_EQ(sim.control_tick(), SimStatus::physics_warning);
  EXPECT_NE(sim.error().find("MuJoCo: bad number"), std::string::npos) << sim.error();
  EXPECT_EQ(sim.outcome().reason, kSimError);
  EXPECT_EQ(sim.control_tick(), SimStatus::stopped);
  // A huge velocity makes the state blow up: MuJoCo's bad-qacc check.
  sim.reset();
  ASSERT_EQ(sim.control_tick(), SimStatus::ok);
  d->qvel[sim.scene().objects()[0].dof + 2] = 1e20;
  EXPECT_EQ(sim.control_tick(), SimStatus::physics_warning);
  EXPECT_NE(sim.error().find("bad number"), std::string::npos) << sim.error();
  sim.reset();
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "MUJOCO_LOG.TXT"));
  std::filesystem::current_path(cwd);
}

TEST(Simulation, ResetReproducesTheRunExactly) {
  auto run = [](Simulation& sim) {
    const auto& arms = sim.scene().spec().arms;
    sim.set_primitive(0, arms[0].mps[0]);
    sim.set_primitive(1, arms[1].mps[0]);
    for (int k = 0; k < 150; ++k) sim.control_tick();
    return sim.features();
  };
  Simulation sim(load_scene("box"));
  const Eigen::VectorXd a = run(sim);
  sim.reset();
  const Eigen::VectorXd b = run(sim);
  EXPECT_EQ(a, b);  // bit for bit
}

TEST(Simulation, ControlRateIsConfigurable) {
  SimConfig config;
  config.control_rate_hz = 50.0;
  Simulation sim(load_scene("simple"), config);
  for (int k = 0; k < 25; ++k) ASSERT_EQ(sim.control_tick(), SimStatus::ok);
  EXPECT_NEAR(sim.time(), 0.5, 1e-9);
  config.control_rate_hz = 300.0;  // not a whole number of 2 ms physics steps
  EXPECT_NE(check(config), "");
  EXPECT_THROW(Simulation(load_scene("simple"), config), ConfigError);
  config.control_rate_hz = 1000.0;
  EXPECT_NE(check(config), "");
  EXPECT_EQ(check(SimConfig{}), "");
}

TEST(Simulation, ControlTickDoesNotAllocate) {
#if !SEQSYNC_COUNT_MALLOC
  GTEST_SKIP() << "allocation counting is off under sanitizers";
#else
  Simulation sim(load_scene("box"));
  const auto& arms = sim.scene().spec().arms;
  double features[11];
  sim.set_primitive(0, arms[0].mps[0]);
  sim.set_primitive(1, arms[1].mps[0]);
  for (int k = 0; k < 10; ++k) sim.control_tick();
  seqsync::test::g_allocations = 0;
  seqsync::test::g_counting = true;
  for (int k = 0; k < 300; ++k) {
    sim.features(features, 11);
    sim.control_tick();
    if (k == 100) sim.set_primitive(0, arms[0].mps[1]);  // MP names fit the short-string buffer
  }
  seqsync::test::g_counting = false;
  EXPECT_EQ(seqsync::test::g_allocations.load(), 0);
#endif
}

}  // namespace
}  // namespace seqsync::sim
