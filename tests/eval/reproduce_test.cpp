#include "seqsync/eval/reproduce.hpp"

#include <gtest/gtest.h>

#include "seqsync/data/error.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/segment/segmenter.hpp"
#include "seqsync/sim/teacher.hpp"

namespace seqsync::eval {
namespace {

const DemoSet& teach_set(const std::string& scene) {
  static const auto make = [](const std::string& s) {
    sim::TeacherConfig tc;
    tc.scene = sim::load_scene(s);
    tc.demonstrations = 10;
    tc.seed = 7;
    return sim::teach(tc).set;
  };
  static const DemoSet box = make("box");
  static const DemoSet simple = make("simple");
  return scene == "box" ? box : simple;
}

const SkillModel& sync_model(const std::string& scene) {
  static const SkillModel box = learn(teach_set("box"), LearnerConfig{});
  static const SkillModel simple = learn(teach_set("simple"), LearnerConfig{});
  return scene == "box" ? box : simple;
}

ReproduceRun run(const std::string& scene, const ReproduceConfig& config, const SkillModel* model = nullptr) {
  sim::Simulation simulation(sim::SceneModel::load(scene));
  return reproduce(model != nullptr ? *model : sync_model(scene), simulation, config);
}

// Every tick at which some flow switched, per group member: members of a sync group switch on one tick.
void expect_members_switch_together(const SkillModel& model, const ReproduceRun& r) {
  for (const auto& group : model.sync_groups) {
    std::vector<long> ticks;
    for (const TransitionId& id : group) {
      for (const SwitchRecord& s : r.switches)
        if (s.flow == id.flow && s.from == id.from && s.to == id.to) ticks.push_back(s.tick);
    }
    if (!ticks.empty()) {
      EXPECT_EQ(ticks.size(), group.size());
      for (long t : ticks) EXPECT_EQ(t, ticks.front());
    }
  }
}

// With and without sensor noise: noise-free, the hands settle exactly on the learned goals, so a
// goal estimated off by millimetres (schunk's Init, where the wam later pushes the box against it)
// would leave the other arm's classifier waiting for ever.
TEST(Reproduce, SyncModelSolvesTheBoxTaskWithEitherArmStartingLate) {
  for (const double noise : {0.0, 0.002})
    for (const std::vector<double>& offsets : {std::vector<double>{0.0, 0.0}, {1.5, 0.0}, {0.0, 1.0}}) {
      ReproduceConfig config;
      config.start_offsets = offsets;
      config.noise = noise;
      const ReproduceRun r = run("box", config);
      EXPECT_TRUE(r.outcome.success()) << "noise " << noise << ", " << offsets[0] << "/" << offsets[1] << ": "
                                       << r.outcome.detail;
      EXPECT_EQ(r.error_cases.async_sync_point, 0);
      for (const auto& gap : r.sync_gaps) {
        ASSERT_TRUE(gap.has_value());
        EXPECT_EQ(*gap, 0);
      }
      expect_members_switch_together(sync_model("box"), r);
      // The recorded run is a valid demonstration of the model's task.
      EXPECT_EQ(r.features.num_samples(), static_cast<int>(r.ticks));
      EXPECT_EQ(r.features.labels.size(), 2u);
    }
}

// The same from the Segmenter's labels and goals (goals.json), noise-free: the Segmenter's goals
// must also be where the hands settled, not where the wam pushed the schunk to.
TEST(Reproduce, SyncModelFromSegmentedLabelsSolvesTheBoxTaskNoiseFree) {
  const DemoSet& truth = teach_set("box");
  const DemoSet segmented = apply_segmentation(truth, segment(truth, SegmenterConfig{}));
  ASSERT_TRUE(segmented.goals.has_value());
  const SkillModel model = learn(segmented, LearnerConfig{});
  for (const std::vector<double>& offsets : {std::vector<double>{0.0, 0.0}, {0.0, 1.0}}) {
    ReproduceConfig config;
    config.start_offsets = offsets;
    const ReproduceRun r = run("box", config, &model);
    EXPECT_TRUE(r.outcome.success()) << offsets[0] << "/" << offsets[1] << ": " << r.outcome.detail;
    EXPECT_EQ(r.error_cases.async_sync_point, 0);
  }
}

TEST(Reproduce, SimpleTaskKeepsAboveHeadOnOneTickInBothStartOrders) {
  for (int late : {0, 1}) {
    ReproduceConfig config;
    config.start_offsets = {late == 0 ? 1.0 : 0.0, late == 1 ? 1.0 : 0.0};
    config.noise = 0.002;
    const ReproduceRun r = run("simple", config);
    ASSERT_EQ(r.sync_gaps.size(), 1u);
    ASSERT_TRUE(r.sync_gaps[0].has_value()) << r.outcome.detail;
    EXPECT_EQ(*r.sync_gaps[0], 0);
    EXPECT_TRUE(r.outcome.success()) << r.outcome.detail;
  }
}

// Bad conditions end with a clear outcome, never a crash.
TEST(Reproduce, NanFeatureIsRejectedAndTheRunEnds) {
  ReproduceConfig config;
  config.nan_from = 1.0;
  config.nan_feature = 0;
  const ReproduceRun r = run("box", config);
  EXPECT_TRUE(r.outcome.decided());
  EXPECT_GT(r.rejected_steps, 0);
  EXPECT_FALSE(r.outcome.success());  // the executor held its MPs: the wam never pushed
  EXPECT_EQ(failure_reason(r), "invalid_input");
}

TEST(Reproduce, VeryLateFlowEndsWithAnOutcome) {
  ReproduceConfig config;
  config.start_offsets = {0.0, 50.0};
  const ReproduceRun r = run("box", config);
  EXPECT_TRUE(r.outcome.decided());
  // The wam waits for its partner at the Lift sync group; nothing switched alone.
  expect_members_switch_together(sync_model("box"), r);
}

TEST(Reproduce, BoxKnockedAwayIsAFailureWithAReason) {
  ReproduceConfig config;
  config.knock_at = 1.0;
  // Along +x, away from both hands (knocked towards a hand, the box bounces back onto the table
  // and the robot carries on).
  config.knock_velocity = Eigen::Vector3d(2.5, 0.0, 1.5);
  const ReproduceRun r = run("box", config);
  EXPECT_TRUE(r.outcome.decided());
  EXPECT_FALSE(r.outcome.success());
  EXPECT_FALSE(r.outcome.reason.empty());
  EXPECT_EQ(failure_reason(r), "dropped_on_floor");
  EXPECT_FALSE(r.outcome.detail.empty());
}

TEST(Reproduce, ModelOfAnotherSceneIsRefused) {
  sim::Simulation simulation(sim::SceneModel::load("box"));
  EXPECT_THROW(reproduce(sync_model("simple"), simulation, ReproduceConfig{}), ConfigError);
  ReproduceConfig bad;
  bad.noise = -1.0;
  EXPECT_THROW(reproduce(sync_model("box"), simulation, bad), ConfigError);
}

}  // namespace
}  // namespace seqsync::eval
