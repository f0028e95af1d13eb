// The built-in scenes' outcome rules (scene files), on states set up in MuJoCo: each rule fires
// for the situation it names and for no other.
#include "seqsync/sim/outcome.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <functional>

#include "seqsync/sim/simulation.hpp"

namespace seqsync::sim {
namespace {

// Moves the box (free joint) to `p` at rest; the arms stay where they are.
void place_box(Simulation& sim, const Eigen::Vector3d& p) {
  mjData* d = sim.mujoco_data();
  const auto& box = sim.scene().objects()[0];
  for (int k = 0; k < 3; ++k) d->qpos[box.qpos + k] = p[k];
  for (int k = 0; k < 6; ++k) d->qvel[box.dof + k] = 0.0;
  mj_forward(sim.mujoco_model(), d);
}

// Ticks until the outcome is decided (or `seconds` pass).
const Outcome& run(Simulation& sim, double seconds) {
  while (!sim.outcome().decided() && sim.time() < seconds) EXPECT_EQ(sim.control_tick(), SimStatus::ok);
  return sim.outcome();
}

TEST(BoxOutcome, BoxAtRestInTheDrawerIsASuccess) {
  Simulation sim(load_scene("box"));
  place_box(sim, {-0.55, 0.17, 0.48});  // above the drawer's bottom (z = 0.40)
  const Outcome& o = run(sim, 5.0);
  EXPECT_TRUE(o.success()) << o.reason << " " << o.detail;
  EXPECT_EQ(o.detail, "the box rests in the drawer");
  EXPECT_GE(o.time, 0.4);  // at rest for 0.4 s first
}

TEST(BoxOutcome, TouchingTheFloorIsADrop) {
  Simulation sim(load_scene("box"));
  place_box(sim, {0.6, 0.0, 0.2});  // beside the table
  const Outcome& o = run(sim, 5.0);
  EXPECT_EQ(o.reason, "dropped_on_floor");
  EXPECT_LT(o.time, 0.5);
}

TEST(BoxOutcome, TableRestCountsOnlyAfterALift) {
  {
    // Left where it starts: nothing is decided until the time limit.
    SimConfig config;
    config.timeout = 2.0;
    Simulation sim(load_scene("box"), config);
    const Outcome& o = run(sim, 5.0);
    EXPECT_EQ(o.reason, kTimeout);
    EXPECT_NEAR(o.time, 2.0, 0.011);
  }
  {
    // Lifted 10 cm and dropped back on the table.
    Simulation sim(load_scene("box"));
    place_box(sim, sim.object_start(0) + Eigen::Vector3d(0.0, 0.0, 0.10));
    const Outcome& o = run(sim, 5.0);
    EXPECT_EQ(o.reason, "left_on_table") << o.detail;
  }
}

TEST(BoxOutcome, RestingElsewhereIsOutsideTheDrawer) {
  // The same drop into the drawer, with the drawer region moved away from where the box lands.
  SceneSpec spec = read_scene_file(resolve_scene("box"));
  spec.regions[0].max.x() = -0.65;
  Simulation sim(SceneModel::load(std::move(spec)));
  place_box(sim, {-0.55, 0.17, 0.48});
  const Outcome& o = run(sim, 5.0);
  EXPECT_EQ(o.reason, "outside_drawer") << o.detail;
}

TEST(BoxOutcome, AHandFarFromItsCommandIsStuck) {
  // With a zero tolerance every hand is "far" from its command: stuck after the rule's 1 s.
  SceneSpec spec = read_scene_file(resolve_scene("box"));
  for (Condition& c : spec.conditions)
    if (c.kind == ConditionKind::tracking_error) c.value = 0.0;
  Simulation sim(SceneModel::load(std::move(spec)));
  const Outcome& o = run(sim, 5.0);
  EXPECT_EQ(o.reason, "arm_stuck");
  EXPECT_NEAR(o.time, 1.0, 0.011);
}

TEST(BoxOutcome, ReasonsAreTheSceneFilesAndDetailsExplain) {
  const auto scene = load_scene("box");
  std::vector<std::string> reasons;
  for (const OutcomeRule& r : scene->spec().outcome) reasons.push_back(r.success ? "success" : r.reason);
  EXPECT_EQ(reasons,
            (std::vector<std::string>{"dropped_on_floor", "arm_stuck", "success", "left_on_table", "outside_drawer"}));
  EXPECT_STREQ(to_string(OutcomeStatus::failure), "failure");
  EXPECT_STREQ(kTimeout, "timeout");
  EXPECT_STREQ(kSimError, "sim_error");
}

// ---- the simple task: order rules on MP activations ----

class SimpleOutcome : public testing::Test {
 protected:
  SimpleOutcome() : sim_(load_scene("simple")) {}
  void go(int flow, const char* mp) {
    const auto& mps = sim_.scene().spec().arms[flow].mps;
    for (const auto& p : mps) {
      if (p.name == mp) {
        ASSERT_EQ(sim_.set_primitive(flow, p), SimStatus::ok);
      }
    }
  }
  // Both hands at Init, then both at FrontOfChest (2 s: arrived).
  void both_to_chest() {
    go(0, "Init");
    go(1, "Init");
    go(0, "FrontOfChest");
    go(1, "FrontOfChest");
    wait(2.0);
  }
  // Ticks for `seconds` (or until decided).
  void wait(double seconds) {
    const double until = sim_.time() + seconds;
    while (!sim_.outcome().decided() && sim_.time() < until - 1e-9) ASSERT_EQ(sim_.control_tick(), SimStatus::ok);
  }
  Simulation sim_;
};

TEST_F(SimpleOutcome, TheDemonstratedOrderSucceeds) {
  go(0, "Init");
  go(1, "Init");
  go(0, "FrontOfChest");
  wait(2.0);
  go(1, "FrontOfChest");
  wait(2.0);
  go(0, "AboveHead");
  go(1, "AboveHead");
  wait(2.0);
  go(1, "Sideways");
  wait(1.0);
  go(0, "Sideways");
  wait(3.0);
  EXPECT_TRUE(sim_.outcome().success()) << sim_.outcome().reason << " " << sim_.outcome().detail;
  EXPECT_EQ(sim_.outcome().detail, "both hands reached Sideways in the demonstrated order");
}

TEST_F(SimpleOutcome, AboveHeadBeforeTheOtherHandReachedTheChestIsAViolation) {
  go(0, "Init");
  go(1, "Init");
  go(0, "FrontOfChest");
  go(1, "FrontOfChest");
  wait(0.1);  // the right hand is on its way
  go(0, "AboveHead");
  wait(0.05);
  EXPECT_EQ(sim_.outcome().reason, "order_violated");
  EXPECT_EQ(sim_.outcome().detail, "the left hand started AboveHead before the right hand had reached FrontOfChest");
}

TEST_F(SimpleOutcome, AboveHeadMustStartTogether) {
  both_to_chest();
  go(0, "AboveHead");
  wait(0.25);
  EXPECT_FALSE(sim_.outcome().decided());  // within 0.3 s
  wait(0.1);
  EXPECT_EQ(sim_.outcome().reason, "order_violated");
  EXPECT_EQ(sim_.outcome().detail, "the hands started AboveHead more than 0.3 s apart");
}

TEST_F(SimpleOutcome, LeftSidewaysFirstAndSkippedMpsAreViolations) {
  both_to_chest();
  go(0, "AboveHead");
  go(1, "AboveHead");
  wait(2.0);
  go(0, "Sideways");
  wait(0.05);
  EXPECT_EQ(sim_.outcome().detail, "the left hand went Sideways before the right hand");
  sim_.reset();
  go(0, "Init");
  go(1, "Init");
  go(1, "AboveHead");  // skips FrontOfChest
  wait(0.05);
  EXPECT_EQ(sim_.outcome().reason, "order_violated");
  EXPECT_NE(sim_.outcome().detail.find("left the demonstrated MP order"), std::string::npos);
  EXPECT_TRUE(sim_.order_broken(1));
  EXPECT_FALSE(sim_.order_broken(0));
}

}  // namespace
}  // namespace seqsync::sim
