#include "seqsync/sync/sync_points.hpp"

#include <gtest/gtest.h>

#include "../test_util.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync {
namespace {

using test::switch_at;

SyncAnalysis analyse(const DemoSet& set, SyncConfig config = {}) {
  return find_sync_points(build_sequence_graphs(set), static_cast<int>(set.demos.size()), config);
}

const TransitionPair* find_pair(const SyncAnalysis& an, const TransitionId& a, const TransitionId& b) {
  for (const auto& p : an.pairs)
    if (p.a == a && p.b == b) return &p;
  return nullptr;
}

// Worked by hand: a switches X->Y at 1.0, 2.0, 3.0 s; b switches P->Q at 1.1, 1.9, 3.2 s.
// Differences -0.1, 0.1, -0.2: mean -1/15 = -0.0667; deviations -1/30, 1/6, -2/15;
// squares sum to 0.046667, over M-1 = 2: variance 0.023333.
TEST(SyncPoints, HandWorkedExample) {
  const DemoSet set = test::labelled_set({"a", "b"}, {{switch_at('X', 'Y', 10, 40), switch_at('P', 'Q', 11, 40)},
                                                      {switch_at('X', 'Y', 20, 40), switch_at('P', 'Q', 19, 40)},
                                                      {switch_at('X', 'Y', 30, 40), switch_at('P', 'Q', 32, 40)}});
  const SyncAnalysis an = analyse(set);
  EXPECT_EQ(an.demonstrations, 3);
  const TransitionId xy{0, 0, 1}, pq{1, 0, 1}, a_start{0, kNoMp, 0}, b_start{1, kNoMp, 0};
  const TransitionPair* p = find_pair(an, xy, pq);
  ASSERT_NE(p, nullptr);
  EXPECT_NEAR(p->mean, -1.0 / 15.0, 1e-12);
  EXPECT_NEAR(p->variance, 0.07 / 3.0, 1e-12);
  EXPECT_TRUE(p->sync);
  // Start of a vs b's switch: differences -1.1, -1.9, -3.2: mean -2.0667, not an SP.
  const TransitionPair* q = find_pair(an, a_start, pq);
  ASSERT_NE(q, nullptr);
  EXPECT_NEAR(q->mean, -6.2 / 3.0, 1e-12);
  EXPECT_FALSE(q->sync);
  // Two starts: mean 0, variance 0, and still never an SP.
  const TransitionPair* s = find_pair(an, a_start, b_start);
  ASSERT_NE(s, nullptr);
  EXPECT_DOUBLE_EQ(s->mean, 0.0);
  EXPECT_DOUBLE_EQ(s->variance, 0.0);
  EXPECT_FALSE(s->sync);
  // 2 x 2 transitions: 4 pairs, one SP, one group.
  EXPECT_EQ(an.pairs.size(), 4u);
  ASSERT_EQ(an.sync_points.size(), 1u);
  EXPECT_EQ(an.sync_points[0].first, xy);
  EXPECT_EQ(an.sync_points[0].second, pq);
  ASSERT_EQ(an.groups.size(), 1u);
  EXPECT_EQ(an.groups[0], (std::vector<TransitionId>{xy, pq}));
  EXPECT_EQ(an.group_of(pq), 0);
  EXPECT_EQ(an.group_of(a_start), -1);
}

// Thesis 3.2 / table 5.1: the variable transition order. Half of the demonstrations switch a
// 2 s before b, half 2 s after: mean 0 but variance 4.57 s^2 (8 demos): not an SP.
TEST(SyncPoints, VariableTransitionOrderIsNotASyncPoint) {
  std::vector<std::vector<std::string>> demos;
  for (int m = 0; m < 8; ++m) {
    const bool a_first = m % 2 == 0;
    demos.push_back({switch_at('X', 'Y', a_first ? 10 : 30, 60), switch_at('P', 'Q', a_first ? 30 : 10, 60)});
  }
  const SyncAnalysis an = analyse(test::labelled_set({"a", "b"}, demos));
  const TransitionPair* p = find_pair(an, {0, 0, 1}, {1, 0, 1});
  ASSERT_NE(p, nullptr);
  EXPECT_NEAR(p->mean, 0.0, 1e-12);
  EXPECT_NEAR(p->variance, 4.0 * 8.0 / 7.0, 1e-9);
  EXPECT_FALSE(p->sync);
  EXPECT_TRUE(an.sync_points.empty());
}

// Thresholds are strict: |mean| < threshold and variance < threshold.
TEST(SyncPoints, ThresholdsAreStrictAndUseAbsoluteMean) {
  // b always switches 0.5 s before a: mean +0.5, variance 0.
  std::vector<std::vector<std::string>> demos(3, {switch_at('X', 'Y', 15, 30), switch_at('P', 'Q', 10, 30)});
  const DemoSet set = test::labelled_set({"a", "b"}, demos);
  EXPECT_TRUE(analyse(set, {0.5, 0.3}).sync_points.empty());
  EXPECT_EQ(analyse(set, {0.51, 0.3}).sync_points.size(), 1u);
  // The other sign: a switches 0.5 s before b, mean -0.5 is as far from zero.
  std::vector<std::vector<std::string>> mirrored(3, {switch_at('X', 'Y', 10, 30), switch_at('P', 'Q', 15, 30)});
  const DemoSet set2 = test::labelled_set({"a", "b"}, mirrored);
  EXPECT_TRUE(analyse(set2, {0.5, 0.3}).sync_points.empty());
  EXPECT_EQ(analyse(set2, {0.51, 0.3}).sync_points.size(), 1u);
}

// Table 5.2: the box-picking task has three SPs (Lift, MoveLeft, LetGo), in three groups.
TEST(SyncPoints, BoxTaskHasThreeSyncPoints) {
  KinematicTeacherConfig config;
  config.task = KinematicTask::box;
  config.demonstrations = 8;
  config.rate_hz = 50;
  const DemoSet set = teach_kinematic(config);
  const SyncAnalysis an = analyse(set);
  ASSERT_EQ(an.sync_points.size(), 3u);
  ASSERT_EQ(an.groups.size(), 3u);
  const char* entered[] = {"Lift", "MoveLeft", "LetGo"};
  for (int k = 0; k < 3; ++k) {
    const auto& [a, b] = an.sync_points[k];
    EXPECT_EQ(set.mp_names[0][a.to], entered[k]);
    EXPECT_EQ(set.mp_names[1][b.to], entered[k]);
    EXPECT_EQ(an.groups[k].size(), 2u);
  }
  // Push -> Lift of the wam pairs with Init -> Lift of the schunk.
  EXPECT_EQ(set.mp_names[0][an.sync_points[0].first.from], "Push");
  EXPECT_EQ(set.mp_names[1][an.sync_points[0].second.from], "Init");
  // Every other pair fails a threshold.
  int sync = 0;
  for (const auto& p : an.pairs) sync += p.sync ? 1 : 0;
  EXPECT_EQ(sync, 3);
  EXPECT_EQ(an.pairs.size(), 5u * 4u);
}

// Table 5.1: the simple task: FrontOfChest pairs have a small mean but a large variance (the
// variable order), AboveHead is the only SP, Sideways (right before left) is not.
TEST(SyncPoints, SimpleTaskHasOnlyTheAboveHeadSyncPoint) {
  KinematicTeacherConfig config;
  config.task = KinematicTask::simple;
  config.demonstrations = 8;
  const DemoSet set = teach_kinematic(config);
  const SyncAnalysis an = analyse(set);
  ASSERT_EQ(an.sync_points.size(), 1u);
  EXPECT_EQ(set.mp_names[0][an.sync_points[0].first.to], "AboveHead");
  EXPECT_EQ(set.mp_names[1][an.sync_points[0].second.to], "AboveHead");
  const int foc_left = 1, foc_right = 1;  // FrontOfChest is the second MP of both flows
  const TransitionPair* foc = find_pair(an, {0, 0, foc_left}, {1, 0, foc_right});
  ASSERT_NE(foc, nullptr);
  EXPECT_LT(std::abs(foc->mean), 1.0);
  EXPECT_GT(foc->variance, 1.0);
  EXPECT_FALSE(foc->sync);
}

// Thesis 6.6: three flows switching together chain into one group of three.
TEST(SyncPoints, ThreeFlowsFormOneGroup) {
  std::vector<std::vector<std::string>> demos;
  for (int m = 0; m < 4; ++m) {
    const int s = 10 + 5 * m;  // different times per demonstration, simultaneous within one
    demos.push_back({switch_at('X', 'Y', s, 50), switch_at('P', 'Q', s + (m % 2), 50), switch_at('U', 'V', s, 50)});
  }
  const SyncAnalysis an = analyse(test::labelled_set({"a", "b", "c"}, demos));
  EXPECT_EQ(an.sync_points.size(), 3u);
  ASSERT_EQ(an.groups.size(), 1u);
  EXPECT_EQ(an.groups[0], (std::vector<TransitionId>{{0, 0, 1}, {1, 0, 1}, {2, 0, 1}}));
}

// A chain that would hold two transitions of one flow cannot switch as one: reported skipped.
TEST(SyncPoints, GroupWithTwoTransitionsOfOneFlowIsSkipped) {
  std::vector<std::vector<std::string>> demos;
  for (int m = 0; m < 3; ++m) {
    const int s = 10 + 7 * m;
    // a: X->Y at s, Y->Z at s+2 (0.2 s later); b: P->Q at s+1, between them.
    demos.push_back({std::string(s, 'X') + "YY" + std::string(40 - s - 2, 'Z'), switch_at('P', 'Q', s + 1, 40)});
  }
  const SyncAnalysis an = analyse(test::labelled_set({"a", "b"}, demos));
  EXPECT_TRUE(an.sync_points.empty());
  EXPECT_TRUE(an.groups.empty());
  int reported = 0;
  for (const auto& s : an.skipped) {
    if (s.reason.find("two transitions of flow a") != std::string::npos) ++reported;
  }
  EXPECT_EQ(reported, 3);  // X->Y, Y->Z and P->Q
  for (const auto& p : an.pairs) EXPECT_FALSE(p.sync);
}

// The thesis's rule (--min-support 1): a transition missing from a demonstration takes no part.
TEST(SyncPoints, TransitionsMissingFromSomeDemonstrationsAreSkipped) {
  // dt = 1 s keeps the switches at 2 s and 4 s well apart from the starts.
  const DemoSet set =
      test::labelled_set({"a", "b"}, {{"XXYYZZ", "PPQQQQ"}, {"XXYYYY", "PPQQQQ"}, {"XXYYZZ", "PPQQQQ"}}, 1.0);
  SyncConfig thesis;
  thesis.min_support = 1.0;
  const SyncAnalysis an = analyse(set, thesis);
  ASSERT_EQ(an.skipped.size(), 1u);
  EXPECT_EQ(an.skipped[0].transition, (TransitionId{0, 1, 2}));
  EXPECT_EQ(an.skipped[0].occurs_in, 2);
  EXPECT_EQ(an.skipped[0].reason, "occurs in 2 of 3 demonstrations");
  for (const auto& p : an.pairs) EXPECT_NE(p.a, an.skipped[0].transition);
}

TEST(SyncPoints, NeedsTwoDemonstrations) {
  const DemoSet set = test::labelled_set({"a", "b"}, {{"XXYY", "PPQQ"}});
  EXPECT_THROW(analyse(set), InputError);
}

TEST(SyncPoints, PairsAreOrderedByFirstFlowThenTime) {
  std::vector<std::vector<std::string>> demos(3, {"XXYYZZ", "PPPQQQ"});
  const SyncAnalysis an = analyse(test::labelled_set({"a", "b"}, demos));
  ASSERT_EQ(an.pairs.size(), 6u);
  // a's transitions in time order: start, X->Y, Y->Z; each paired with b's start then P->Q.
  EXPECT_TRUE(an.pairs[0].a.is_start());
  EXPECT_TRUE(an.pairs[0].b.is_start());
  EXPECT_FALSE(an.pairs[1].b.is_start());
  EXPECT_EQ(an.pairs[2].a, (TransitionId{0, 0, 1}));
  EXPECT_EQ(an.pairs[4].a, (TransitionId{0, 1, 2}));
}

// A handover, worked by hand (samples of 0.1 s): the giver brings (A), holds (H) and opens (O);
// the receiver waits (W) and closes (C). Close -> open lags 1.0, 0.3 and 1.5 s: always the same
// order, too far apart and too varied for a synchronisation point; hold -> close lags 0.5, 0.6 and
// 0.7 s (|mean| 0.6 s, above the 0.5 s threshold). Both are order constraints; the giver's own
// bring-before-open is structure, not a constraint.
TEST(OrderConstraints, HandoverWorkedByHand) {
  const auto demo = [](int hold, int open, int close) {
    return std::vector<std::string>{
        std::string(hold, 'A') + std::string(open - hold, 'H') + std::string(40 - open, 'O'),
        switch_at('W', 'C', close, 40)};
  };
  const DemoSet set = test::labelled_set({"giver", "receiver"}, {demo(10, 25, 15), demo(12, 21, 18), demo(9, 31, 16)});
  const SyncAnalysis an = analyse(set);
  EXPECT_TRUE(an.sync_points.empty());
  const TransitionId bring_hold{0, 0, 1}, hold_open{0, 1, 2}, wait_close{1, 0, 1};
  ASSERT_EQ(an.order_constraints.size(), 2u);
  const OrderConstraint& first = an.order_constraints[0];
  EXPECT_EQ(first.before, bring_hold);
  EXPECT_EQ(first.after, wait_close);
  EXPECT_NEAR(first.min_lag, 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(first.support, 1.0);
  EXPECT_EQ(first.demonstrations, 3);
  const OrderConstraint& second = an.order_constraints[1];
  EXPECT_EQ(second.before, wait_close);
  EXPECT_EQ(second.after, hold_open);
  EXPECT_NEAR(second.min_lag, 0.3, 1e-9);
  // A minimum lag above what was seen leaves only the first.
  SyncConfig strict;
  strict.order_min_lag = 0.4;
  const SyncAnalysis s = analyse(set, strict);
  ASSERT_EQ(s.order_constraints.size(), 1u);
  EXPECT_EQ(s.order_constraints[0].after, wait_close);
}

// Where the order varies (the simple task's FrontOfChest: either hand first) there is none.
TEST(OrderConstraints, NoneWhereTheOrderVaries) {
  const DemoSet set = test::labelled_set({"a", "b"}, {{switch_at('X', 'Y', 10, 40), switch_at('P', 'Q', 25, 40)},
                                                      {switch_at('X', 'Y', 25, 40), switch_at('P', 'Q', 10, 40)},
                                                      {switch_at('X', 'Y', 12, 40), switch_at('P', 'Q', 30, 40)}});
  EXPECT_TRUE(analyse(set).order_constraints.empty());
}

// An order the flows' own order and a synchronisation point imply is not a constraint: a's X -> Y
// always precedes b's P -> Q, but a's Y -> Z switches with it.
TEST(OrderConstraints, WhatTheStructureImpliesIsLeftOut) {
  const auto demo = [](int first, int joint) {
    return std::vector<std::string>{
        std::string(first, 'X') + std::string(joint - first, 'Y') + std::string(40 - joint, 'Z'),
        switch_at('P', 'Q', joint, 40)};
  };
  const DemoSet set = test::labelled_set({"a", "b"}, {demo(5, 20), demo(8, 30), demo(6, 22)});
  const SyncAnalysis an = analyse(set);
  ASSERT_EQ(an.sync_points.size(), 1u);
  EXPECT_TRUE(an.order_constraints.empty());
  // With b one sample (0.1 s) behind and a mean threshold below that, there is no synchronisation
  // point: Y -> Z before P -> Q is a constraint, and X -> Y before P -> Q follows from it.
  const auto late = [](int first, int joint) {
    return std::vector<std::string>{
        std::string(first, 'X') + std::string(joint - first, 'Y') + std::string(40 - joint, 'Z'),
        switch_at('P', 'Q', joint + 1, 40)};
  };
  SyncConfig strict;
  strict.mean_threshold = 0.05;
  const SyncAnalysis s = analyse(test::labelled_set({"a", "b"}, {late(5, 20), late(8, 30), late(6, 22)}), strict);
  EXPECT_TRUE(s.sync_points.empty());
  ASSERT_EQ(s.order_constraints.size(), 1u);
  EXPECT_EQ(s.order_constraints[0].before, (TransitionId{0, 1, 2}));
  EXPECT_EQ(s.order_constraints[0].after, (TransitionId{1, 0, 1}));
  EXPECT_NEAR(s.order_constraints[0].min_lag, 0.1, 1e-9);
}

TEST(SyncPoints, ConfigIsChecked) {
  EXPECT_EQ(check(SyncConfig{}), "");
  EXPECT_NE(check(SyncConfig{0.0, 0.3}), "");
  EXPECT_NE(check(SyncConfig{0.5, -1.0}), "");
  EXPECT_NE(check(SyncConfig{0.5, 0.3, 0.0}), "");
  SyncConfig no_lag;
  no_lag.order_min_lag = 0.0;
  EXPECT_NE(check(no_lag).find("minimum lag"), std::string::npos);
}

}  // namespace
}  // namespace seqsync
