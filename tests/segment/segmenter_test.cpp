// The Segmenter against ground truth: the kinematic teacher's box and simple sets (labels known
// exactly) must come back with >= 98 % label accuracy, a median transition timing error of at most
// two samples, and the same synchronisation points after matching MP names.
#include "seqsync/segment/segmenter.hpp"

#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include "segment_test_util.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/segment/score.hpp"
#include "seqsync/sync/sync_points.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync {
namespace {

DemoSet kinematic(KinematicTask task, int demos, std::uint64_t seed) {
  KinematicTeacherConfig config;
  config.task = task;
  config.demonstrations = demos;
  config.seed = seed;
  return teach_kinematic(config);
}

TEST(Segmenter, KinematicBoxTaskMatchesGroundTruth) {
  const DemoSet truth = kinematic(KinematicTask::box, 10, 1);
  const test::SegmenterCheck r = test::check_against_truth(truth, SegmenterConfig{});
  EXPECT_EQ(r.mps, (std::vector<int>{5, 4}));
  EXPECT_TRUE(r.same_sync_points) << r.report;
  // The thesis's three SPs: Lift, MoveLeft and LetGo start together.
  EXPECT_EQ(r.truth_sync_points, 3u);
}

TEST(Segmenter, KinematicSimpleTaskMatchesGroundTruth) {
  const DemoSet truth = kinematic(KinematicTask::simple, 10, 1);
  const test::SegmenterCheck r = test::check_against_truth(truth, SegmenterConfig{});
  EXPECT_EQ(r.mps, (std::vector<int>{4, 4}));
  EXPECT_TRUE(r.same_sync_points) << r.report;
}

// Statistically: over seeded sets of both tasks, noise levels and rates, the acceptance bounds hold
// in every trial (a single failure is a regression worth seeing).
TEST(Segmenter, AcceptanceHoldsOverSeedsRatesAndNoise) {
  int trials = 0;
  for (KinematicTask task : {KinematicTask::box, KinematicTask::simple}) {
    for (std::uint64_t seed = 2; seed <= 4; ++seed) {
      KinematicTeacherConfig config;
      config.task = task;
      config.demonstrations = 6;
      config.seed = seed;
      config.rate_hz = seed == 3 ? 100.0 : 50.0;
      config.noise = seed == 4 ? 0.002 : 0.0005;
      SCOPED_TRACE("task " + std::to_string(static_cast<int>(task)) + " seed " + std::to_string(seed));
      test::check_against_truth(teach_kinematic(config), SegmenterConfig{});
      ++trials;
    }
  }
  EXPECT_EQ(trials, 6);
}

TEST(Segmenter, GoalsFollowTheBoxWhereTheBoxVaries) {
  const DemoSet truth = kinematic(KinematicTask::box, 8, 5);
  const Segmentation seg = segment(truth, SegmenterConfig{});
  const DemoSet out = apply_segmentation(truth, seg);
  ASSERT_TRUE(out.goals.has_value());
  // The wam's goals are scripted relative to the box (its start is random): every wam MP is in the
  // box frame, with the Push goal 18 cm further along x than the Init goal.
  const FlowSegmentation& wam = seg.flows[0];
  ASSERT_EQ(wam.goals.size(), 5u);
  for (const auto& g : wam.goals) EXPECT_EQ(g.frame, "box");
  EXPECT_NEAR(wam.goals[1].goal[0] - wam.goals[0].goal[0], 0.18, 0.01);
  // goals.json holds every MP of every flow, one value per control, and reads back.
  const std::string json = goals_to_json(*out.goals);
  const GoalSet back = parse_goals_json(json, "goals.json", &out.task);
  EXPECT_EQ(back.flows.at("wam").size(), 5u);
  EXPECT_EQ(back.flows.at("schunk").size(), 4u);
  EXPECT_EQ(back.find("wam", "wam_mp1")->goal.size(), 3);
}

TEST(Segmenter, NamesLabelsAndOptions) {
  DemoSet truth = kinematic(KinematicTask::simple, 4, 6);
  const Segmentation seg = segment(truth, SegmenterConfig{});
  EXPECT_EQ(seg.flows[0].mp_names, (std::vector<std::string>{"left_mp0", "left_mp1", "left_mp2", "left_mp3"}));
  EXPECT_EQ(seg.flows[0].labels[0][0], 0);  // k in order of first appearance
  // Labels of the input are ignored: an unlabelled copy segments the same way.
  DemoSet unlabelled = truth;
  for (auto& d : unlabelled.demos) d.labels.clear();
  const Segmentation again = segment(unlabelled, SegmenterConfig{});
  EXPECT_EQ(again.flows[1].labels, seg.flows[1].labels);
  // A given number of MPs is fitted instead of choosing by BIC.
  SegmenterConfig fixed;
  fixed.num_mps["right"] = 3;
  const Segmentation three = segment(truth, fixed);
  EXPECT_LE(three.flows[1].mp_names.size(), 3u);
  EXPECT_TRUE(three.flows[1].bic.empty());
  EXPECT_EQ(three.flows[0].bic.size(), 10u);
  fixed.num_mps = {{"nope", 2}};
  EXPECT_THROW(segment(truth, fixed), ConfigError);  // a setting that cannot work, not bad data
  fixed.num_mps = {{"left", 0}};
  EXPECT_NE(check(fixed), "");
  EXPECT_EQ(check(SegmenterConfig{}), "");
  // Object frames: none for flows whose controls are not three coordinates.
  EXPECT_TRUE(object_frames(truth.task, 0).empty());  // the simple task has no objects
  const DemoSet box = kinematic(KinematicTask::box, 1, 1);
  EXPECT_EQ(object_frames(box.task, 0), (std::vector<std::string>{"box"}));
}

}  // namespace
}  // namespace seqsync
