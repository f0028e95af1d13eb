#include "seqsync/sim/outcome.hpp"

#include <gtest/gtest.h>

namespace seqsync::sim {
namespace {

// Synthetic box trajectories: the rules see only observations.
const Eigen::Vector3d kStart(0.0, 0.0, 0.80), kDrawerMin(-0.75, -0.05, 0.40), kDrawerMax(-0.35, 0.39, 0.58);

BoxOutcomeRules box_rules(double timeout = 30.0) {
  return BoxOutcomeRules(BoxOutcomeConfig{}, kStart, kDrawerMin, kDrawerMax, timeout, {"wam", "schunk"});
}

BoxObservation at(double t, const Eigen::Vector3d& box, double speed = 0.0) {
  BoxObservation o;
  o.t = t;
  o.box = box;
  o.speed = speed;
  return o;
}

TEST(BoxOutcome, BoxAtRestInTheDrawerIsASuccess) {
  auto rules = box_rules();
  BoxObservation o = at(1.0, {-0.55, 0.17, 1.0}, 0.5);
  o.held = true;
  EXPECT_FALSE(rules.observe(o).decided());
  // Falling: not at rest.
  EXPECT_FALSE(rules.observe(at(2.0, {-0.55, 0.17, 0.7}, 2.0)).decided());
  BoxObservation in = at(2.5, {-0.55, 0.17, 0.45});
  in.on_drawer = true;
  EXPECT_FALSE(rules.observe(in).decided());  // not yet at rest long enough
  in.t = 2.95;
  const Outcome& out = rules.observe(in);
  EXPECT_TRUE(out.success());
  EXPECT_EQ(out.reason, FailureReason::none);
  EXPECT_DOUBLE_EQ(out.time, 2.95);
  // Latched.
  EXPECT_TRUE(rules.observe(at(5.0, {0, 0, 0.05}, 0.0)).success());
}

TEST(BoxOutcome, TouchingTheFloorIsADrop) {
  auto rules = box_rules();
  BoxObservation o = at(3.0, {0.1, 0.3, 0.05}, 1.0);
  o.on_floor = true;
  const Outcome& out = rules.observe(o);
  EXPECT_EQ(out.status, OutcomeStatus::failure);
  EXPECT_EQ(out.reason, FailureReason::dropped_on_floor);
  EXPECT_STREQ(to_string(out.reason), "dropped_on_floor");
}

TEST(BoxOutcome, TableRestCountsOnlyAfterALift) {
  auto rules = box_rules();
  BoxObservation still = at(0.0, kStart);
  still.on_table = true;
  for (int k = 0; k < 100; ++k) {
    still.t = 0.01 * k;
    ASSERT_FALSE(rules.observe(still).decided());  // the box waiting at its start
  }
  BoxObservation up = at(2.0, kStart + Eigen::Vector3d(0, 0, 0.2), 0.3);
  up.held = true;
  rules.observe(up);
  BoxObservation fallen = at(3.0, kStart + Eigen::Vector3d(0.05, 0, 0));
  fallen.on_table = true;
  rules.observe(fallen);
  fallen.t = 3.5;
  EXPECT_EQ(rules.observe(fallen).reason, FailureReason::left_on_table);
}

TEST(BoxOutcome, RestingElsewhereIsOutsideTheDrawer) {
  auto rules = box_rules();
  BoxObservation rim = at(4.0, {-0.34, 0.17, 0.63});  // on the drawer's right wall
  rim.on_drawer = true;
  rules.observe(rim);
  rim.t = 4.5;
  EXPECT_EQ(rules.observe(rim).reason, FailureReason::outside_drawer);
}

TEST(BoxOutcome, AHandFarFromItsCommandIsStuck) {
  auto rules = box_rules();
  BoxObservation o = at(1.0, kStart, 0.0);
  o.held = true;
  o.tracking_error = {0.0, 0.12};
  rules.observe(o);
  o.t = 1.5;
  o.tracking_error = {0.0, 0.02};  // recovered: the clock restarts
  rules.observe(o);
  o.tracking_error = {0.0, 0.12};
  for (double t = 2.0; t < 2.95; t += 0.1) {
    o.t = t;
    ASSERT_FALSE(rules.observe(o).decided());
  }
  o.t = 3.0;
  const Outcome& out = rules.observe(o);
  EXPECT_EQ(out.reason, FailureReason::arm_stuck);
  EXPECT_NE(out.detail.find("schunk"), std::string::npos) << out.detail;
}

TEST(BoxOutcome, UndecidedRunsTimeOut) {
  auto rules = box_rules(10.0);
  BoxObservation o = at(9.99, kStart + Eigen::Vector3d(0, 0, 0.2), 0.0);
  o.held = true;
  EXPECT_FALSE(rules.observe(o).decided());
  o.t = 10.0;
  EXPECT_EQ(rules.observe(o).reason, FailureReason::timeout);
}

// ---- simple task ----

SimpleObservation simple_at(double t, SimpleMp left, SimpleMp right, bool left_reached = false,
                            bool right_reached = false) {
  SimpleObservation o;
  o.t = t;
  o.mp = {left, right};
  o.reached = {left_reached, right_reached};
  return o;
}

using M = SimpleMp;

TEST(SimpleOutcome, TheDemonstratedOrderSucceeds) {
  SimpleOutcomeRules rules(SimpleOutcomeConfig{}, 30.0);
  EXPECT_FALSE(rules.observe(simple_at(0.0, M::Init, M::Init)).decided());
  rules.observe(simple_at(1.0, M::FrontOfChest, M::Init));
  rules.observe(simple_at(2.0, M::FrontOfChest, M::Init, true));
  rules.observe(simple_at(3.0, M::FrontOfChest, M::FrontOfChest, true));
  rules.observe(simple_at(4.0, M::FrontOfChest, M::FrontOfChest, true, true));
  rules.observe(simple_at(5.0, M::AboveHead, M::AboveHead));
  rules.observe(simple_at(7.0, M::AboveHead, M::Sideways));
  rules.observe(simple_at(9.0, M::Sideways, M::Sideways, false, true));
  const Outcome& out = rules.observe(simple_at(10.0, M::Sideways, M::Sideways, true, true));
  EXPECT_TRUE(out.success()) << out.detail;
}

TEST(SimpleOutcome, AboveHeadBeforeTheOtherHandReachedTheChestIsAViolation) {
  // Thesis 5.1.3: with the implicit approach the first hand switches to AboveHead too early.
  SimpleOutcomeRules rules(SimpleOutcomeConfig{}, 30.0);
  rules.observe(simple_at(1.0, M::FrontOfChest, M::Init));
  rules.observe(simple_at(2.0, M::FrontOfChest, M::FrontOfChest, true));
  const Outcome& out = rules.observe(simple_at(2.5, M::AboveHead, M::FrontOfChest));
  EXPECT_EQ(out.reason, FailureReason::order_violated);
  EXPECT_NE(out.detail.find("left hand started AboveHead before the right"), std::string::npos) << out.detail;
}

TEST(SimpleOutcome, AboveHeadMustStartTogether) {
  SimpleOutcomeRules rules(SimpleOutcomeConfig{}, 30.0);
  rules.observe(simple_at(1.0, M::FrontOfChest, M::FrontOfChest, true, true));
  rules.observe(simple_at(2.0, M::FrontOfChest, M::AboveHead, true, false));
  EXPECT_FALSE(rules.observe(simple_at(2.2, M::FrontOfChest, M::AboveHead, true, false)).decided());
  EXPECT_EQ(rules.observe(simple_at(2.4, M::FrontOfChest, M::AboveHead, true, false)).reason,
            FailureReason::order_violated);
}

TEST(SimpleOutcome, LeftSidewaysFirstAndSkippedMpsAreViolations) {
  SimpleOutcomeRules rules(SimpleOutcomeConfig{}, 30.0);
  rules.observe(simple_at(1.0, M::FrontOfChest, M::FrontOfChest, true, true));
  rules.observe(simple_at(2.0, M::AboveHead, M::AboveHead));
  const Outcome& out = rules.observe(simple_at(3.0, M::Sideways, M::AboveHead));
  EXPECT_EQ(out.reason, FailureReason::order_violated);
  EXPECT_NE(out.detail.find("left hand went Sideways before the right"), std::string::npos);

  SimpleOutcomeRules skip(SimpleOutcomeConfig{}, 30.0);
  EXPECT_EQ(skip.observe(simple_at(1.0, M::AboveHead, M::Init)).reason, FailureReason::order_violated);
}

TEST(SimpleOutcome, ReasonNamesAreStable) {
  EXPECT_STREQ(to_string(FailureReason::order_violated), "order_violated");
  EXPECT_STREQ(to_string(FailureReason::left_on_table), "left_on_table");
  EXPECT_STREQ(to_string(FailureReason::outside_drawer), "outside_drawer");
  EXPECT_STREQ(to_string(FailureReason::arm_stuck), "arm_stuck");
  EXPECT_STREQ(to_string(FailureReason::timeout), "timeout");
  EXPECT_STREQ(to_string(OutcomeStatus::success), "success");
}

}  // namespace
}  // namespace seqsync::sim
