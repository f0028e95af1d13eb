#include "seqsync/rosnode/live_executor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../../bench/malloc_counter.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/eval/reproduce.hpp"
#include "seqsync/execute/executor.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync {
namespace {

DemoSet box_set(int demos) {
  KinematicTeacherConfig config;
  config.task = KinematicTask::box;
  config.demonstrations = demos;
  config.rate_hz = 50;
  config.seed = 1;
  return teach_kinematic(config);
}

const SkillModel& box_model() {
  static const SkillModel model = learn(box_set(6), LearnerConfig{});
  return model;
}

// Feeding every feature each tick, the live executor decides as the Executor does on the same
// samples (a second ExecutorState stepped directly), resolves goals as reproduce's MPs say, and
// allocates nothing on the tick path.
TEST(LiveExecutor, DecidesAsTheExecutorAndAllocatesNothing) {
  const SkillModel& model = box_model();
  const Demonstration d = box_set(2).demos[1];
  const int n = static_cast<int>(model.task.features.size());
  LiveExecutor live(model, LiveConfig{}, std::vector<bool>(static_cast<size_t>(n), true));
  ExecutorState reference(model);
  reset(model, reference, {d.t[0], d.t[0]});
  live.start(d.t[0]);
  long switches = 0, allocations = 0;
  for (int i = 0; i < d.num_samples(); ++i) {
    seqsync::test::g_allocations = 0;
    seqsync::test::g_counting = true;
    for (int f = 0; f < n; ++f) live.set_feature(f, d.F(f, i), d.t[i]);
    const TickResult r = live.tick(d.t[i]);
    seqsync::test::g_counting = false;
    allocations += seqsync::test::g_allocations.load();
    ASSERT_EQ(r, TickResult::stepped);
    step(model, reference, d.t[i], d.F.col(i).data(), n);
    for (int c = 0; c < live.num_flows(); ++c) {
      ASSERT_EQ(live.node(c), reference.flows[static_cast<size_t>(c)].node) << "sample " << i;
      EXPECT_EQ(live.switched(c), reference.flows[static_cast<size_t>(c)].switched);
      if (!live.switched(c)) continue;
      ++switches;
      // The goal by hand: the model node's goal, plus the frame object's position at the switch.
      const ModelNode& node = model.flows[static_cast<size_t>(c)].nodes[static_cast<size_t>(live.node(c))];
      Eigen::Vector3d want(node.goal[0], node.goal[1], node.goal[2]);
      if (node.goal_frame != "world") {
        const int x = model.task.feature_index(node.goal_frame + ".x");
        want += Eigen::Vector3d(d.F(x, i), d.F(x + 1, i), d.F(x + 2, i));
      }
      EXPECT_LT((live.goal(c) - want).norm(), 1e-12) << node.mp;
      EXPECT_EQ(live.mp_name(c), node.mp);
    }
  }
#if SEQSYNC_COUNT_MALLOC
  EXPECT_EQ(allocations, 0);
#endif
  EXPECT_GE(switches, 9);  // the run went through the task
}

// An input older than max_age holds every flow (stale, no step), naming the input; fresh values
// resume the run where it was, without a restart.
TEST(LiveExecutor, StaleInputHoldsEveryFlowThenResumes) {
  const SkillModel& model = box_model();
  const Demonstration d = box_set(2).demos[1];
  const int n = static_cast<int>(model.task.features.size());
  LiveConfig config;
  config.max_age = 0.25;  // not a multiple of the 0.02 s sample period: no tie
  LiveExecutor live(model, config, std::vector<bool>(static_cast<size_t>(n), true));
  EXPECT_EQ(live.tick(d.t[0]), TickResult::not_started);
  live.start(d.t[0]);
  // Nothing has arrived yet: stale from the first tick (the flows, not yet started, say so).
  EXPECT_EQ(live.tick(d.t[0] - 0.01), TickResult::stale);
  EXPECT_EQ(live.status(0), LiveStatus::not_started);
  EXPECT_EQ(live.stale_feature(), 0);
  EXPECT_TRUE(std::isinf(live.stale_age()));
  const int box_x = model.task.feature_index("box.x");
  const int half = d.num_samples() / 2;
  std::vector<int> held;
  for (int i = 0; i < d.num_samples(); ++i) {
    const bool box_lost = i >= half && i < half + 30;  // 30 samples at 50 Hz: 0.6 s without box.x
    for (int f = 0; f < n; ++f)
      if (!(box_lost && f == box_x)) live.set_feature(f, d.F(f, i), d.t[i]);
    const TickResult r = live.tick(d.t[i]);
    const double age = d.t[i] - d.t[half - 1];
    if (box_lost && age > config.max_age) {
      ASSERT_EQ(r, TickResult::stale) << i;
      EXPECT_EQ(live.stale_feature(), box_x);
      EXPECT_NEAR(live.stale_age(), age, 1e-12);
      for (int c = 0; c < live.num_flows(); ++c) {
        EXPECT_EQ(live.status(c), LiveStatus::stale);
        EXPECT_FALSE(live.switched(c));
      }
      if (held.empty())
        for (int c = 0; c < live.num_flows(); ++c) held.push_back(live.node(c));
      for (int c = 0; c < live.num_flows(); ++c) EXPECT_EQ(live.node(c), held[static_cast<size_t>(c)]);
    } else {
      ASSERT_EQ(r, TickResult::stepped) << i << " " << live.stale_feature() << " " << live.stale_age() << " " << age;
      for (int c = 0; c < live.num_flows(); ++c) EXPECT_NE(live.status(c), LiveStatus::stale);
    }
  }
  ASSERT_FALSE(held.empty());
  // It went on to the flows' last MPs.
  for (int c = 0; c < live.num_flows(); ++c)
    EXPECT_EQ(live.mp_name(c), model.flows[static_cast<size_t>(c)].nodes.back().mp) << c;
}

// A non-finite input is rejected as the Executor rejects it: every flow keeps its MP.
TEST(LiveExecutor, NonFiniteInputIsRejected) {
  const SkillModel& model = box_model();
  const Demonstration d = box_set(2).demos[1];
  const int n = static_cast<int>(model.task.features.size());
  LiveExecutor live(model, LiveConfig{}, std::vector<bool>(static_cast<size_t>(n), true));
  live.start(d.t[0]);
  for (int i = 0; i < 5; ++i) {
    for (int f = 0; f < n; ++f) live.set_feature(f, d.F(f, i), d.t[i]);
    live.tick(d.t[i]);
  }
  const int before = live.node(0);
  live.set_feature(0, std::nan(""), d.t[5]);
  EXPECT_EQ(live.tick(d.t[5]), TickResult::stepped);
  EXPECT_TRUE(live.rejected());
  for (int c = 0; c < live.num_flows(); ++c) EXPECT_EQ(live.status(c), LiveStatus::rejected);
  EXPECT_EQ(live.node(0), before);
  EXPECT_EQ(live.tick(d.t[5]), TickResult::same_time);
}

TEST(LiveExecutor, ChecksItsConfig) {
  const SkillModel& model = box_model();
  LiveConfig config;
  config.max_age = 0.0;
  EXPECT_NE(check(config, model), "");
  config.max_age = 0.5;
  config.start_offsets = {0.0, -1.0};
  EXPECT_NE(check(config, model), "");
  config.start_offsets = {0.0, 0.0, 0.0};
  EXPECT_NE(check(config, model), "");
  const std::vector<bool> fed(model.task.features.size(), true);
  EXPECT_THROW({ const LiveExecutor live(model, config, fed); }, ConfigError);
}

}  // namespace
}  // namespace seqsync
