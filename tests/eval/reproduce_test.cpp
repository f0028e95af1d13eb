#include "seqsync/eval/reproduce.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>

#include "seqsync/data/error.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/learn/switch_score.hpp"
#include "seqsync/segment/segmenter.hpp"
#include "seqsync/sequence/sequence_graph.hpp"
#include "seqsync/sim/bare_physics.hpp"
#include "seqsync/sim/teacher.hpp"
#include "seqsync/sync/sync_points.hpp"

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

// Recording the switch scores is beside the executor's step: the run is the same with and without,
// and each flow's score is the switch score of its node's classifier on the features the executor
// saw (noise-free here, so the recorded true features): computed again, tick by tick. A model of 4
// demonstrations keeps the test cheap (its own process under ctest).
TEST(Reproduce, SwitchScoresAreRecordedBesideTheRunWithoutChangingIt) {
  sim::TeacherConfig tc;
  tc.scene = sim::load_scene("simple");
  tc.demonstrations = 4;
  tc.seed = 7;
  const SkillModel model = learn(sim::teach(tc).set, LearnerConfig{});
  ReproduceConfig config;
  config.start_offsets = {0.0, 0.7};
  const ReproduceRun plain = run("simple", config, &model);
  config.record_switch_scores = true;
  const ReproduceRun scored = run("simple", config, &model);
  EXPECT_TRUE(plain.switch_scores.empty());
  ASSERT_EQ(scored.switches.size(), plain.switches.size());
  for (size_t k = 0; k < plain.switches.size(); ++k) EXPECT_EQ(scored.switches[k].tick, plain.switches[k].tick);
  EXPECT_EQ(scored.ticks, plain.ticks);
  ASSERT_EQ(scored.switch_scores.size(), model.flows.size());
  DecisionScratch scratch;
  for (const ModelFlow& f : model.flows)
    for (const ModelNode& n : f.nodes) scratch.reserve(n.classifier);
  for (size_t c = 0; c < model.flows.size(); ++c) {
    ASSERT_EQ(scored.switch_scores[c].size(), static_cast<size_t>(scored.ticks));
    int scored_ticks = 0;
    for (long i = 0; i < scored.ticks; ++i) {
      // The node at the tick's start: the previous tick's (before the start: none, NaN).
      const int node = i > 0 ? scored.nodes[c][i - 1] : -1;
      const double s = scored.switch_scores[c][i];
      if (node < 0 || model.flows[c].nodes[node].classifier.kind == ClassifierKind::terminal) {
        EXPECT_TRUE(std::isnan(s)) << c << " " << i;
        continue;
      }
      const double margin =
          switch_margin(model.flows[c].nodes[node].classifier, scored.features.F.col(i).data(), scratch);
      EXPECT_DOUBLE_EQ(s, 1.0 / (1.0 + std::exp(-margin))) << c << " " << i;
      ++scored_ticks;
    }
    EXPECT_GT(scored_ticks, 100);
  }
}

// `seqsync bench`'s bare MuJoCo reference replays a run's recorded controls through the physics
// alone: that must be the run's own motion (qpos of every tick, bit for bit), so the figure times
// the same physics (grasp contacts and all) without the control layer.
TEST(Reproduce, RecordedControlsReplayTheSameMotionThroughThePhysicsAlone) {
  sim::Simulation simulation(sim::SceneModel::load("box"));
  ReproduceConfig config;
  config.start_offsets = {0.0, 0.4};
  config.noise = 0.002;
  const ReproduceRun plain = reproduce(sync_model("box"), simulation, config);
  config.record_controls = true;
  const ReproduceRun run = reproduce(sync_model("box"), simulation, config);
  ASSERT_TRUE(run.outcome.success()) << run.outcome.detail;
  EXPECT_EQ(plain.controls.size(), 0);
  EXPECT_EQ(run.ticks, plain.ticks);  // recording changes nothing
  EXPECT_EQ(run.qpos, plain.qpos);
  const mjModel* m = simulation.mujoco_model();
  ASSERT_EQ(run.controls.rows(), m->nu);
  ASSERT_EQ(run.controls.cols(), run.ticks);
  ASSERT_GT(run.ticks, 300);

  simulation.reset();
  mjData* d = simulation.mujoco_data();
  for (Eigen::Index k = 0; k + 1 < run.controls.cols(); ++k) {
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = run.controls(i, k);
    ASSERT_EQ(simulation.physics_tick(), sim::SimStatus::ok) << k;
    // qpos is recorded at each tick's start: after tick k, tick k + 1's.
    for (int i = 0; i < m->nq; ++i) ASSERT_EQ(d->qpos[i], run.qpos(i, k + 1)) << "tick " << k + 1 << " qpos " << i;
  }
  EXPECT_EQ(simulation.ticks(), 0);  // physics ticks are not control ticks

  EXPECT_GT(sim::bare_physics_realtime_factor(simulation, run.controls), 0.0);
  EXPECT_THROW(sim::bare_physics_realtime_factor(simulation, run.controls.topRows(m->nu - 1)), ConfigError);
  EXPECT_THROW(sim::bare_physics_realtime_factor(simulation, Eigen::MatrixXd(m->nu, 0)), ConfigError);
  EXPECT_GT(sim::bare_physics_at_rest_realtime_factor(simulation, 1.0), 0.0);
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

// ---- Faults in closed loop (issue 15) ----

// Every form of --fault, hand-checked, and the errors a user gets.
TEST(Faults, ParseEveryForm) {
  const Task task = sim::scene_task(sim::load_scene("simple")->spec(), 100.0);  // the scene's task
  const Fault block = parse_fault("block:right:1.5:8", task);
  EXPECT_EQ(block.kind, Fault::Kind::block);
  EXPECT_EQ(block.flow, task.flow_index("right"));
  EXPECT_EQ(block.at, 1.5);
  EXPECT_EQ(block.seconds, 8.0);
  const Fault freeze = parse_fault("freeze:left.z:2:40", task);
  EXPECT_EQ(freeze.kind, Fault::Kind::freeze);
  EXPECT_EQ(freeze.feature, task.feature_index("left.z"));
  EXPECT_EQ(freeze.ticks, 40);
  EXPECT_EQ(parse_fault("drop:right.x:0:5", task).kind, Fault::Kind::drop);
  const Fault nan = parse_fault("nan:3:20", task);
  EXPECT_EQ(nan.kind, Fault::Kind::nan);
  EXPECT_EQ(nan.at, 3.0);
  EXPECT_EQ(nan.ticks, 20);
  const Fault delay = parse_fault("delay:left:10", task);
  EXPECT_EQ(delay.kind, Fault::Kind::delay);
  EXPECT_EQ(delay.seconds, 10.0);
  const Fault knock = parse_fault("knock:4:0,-1,2.5", task);
  EXPECT_EQ(knock.kind, Fault::Kind::knock);
  EXPECT_EQ(knock.velocity, Eigen::Vector3d(0.0, -1.0, 2.5));
  EXPECT_EQ(parse_fault("knock:4", task).velocity, Fault{}.velocity);

  const auto error = [&](const std::string& text) {
    try {
      parse_fault(text, task);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << "accepted " << text;
    return std::string();
  };
  EXPECT_NE(error("block:schunk:1:2").find("unknown flow 'schunk' (flows: left, right)"), std::string::npos);
  EXPECT_NE(error("delay:left:10.5").find("SECONDS must be a number in [0, 10]"), std::string::npos);
  EXPECT_NE(error("freeze:left.w:1:2").find("unknown feature 'left.w'"), std::string::npos);
  EXPECT_NE(error("nan:1:0").find("TICKS"), std::string::npos);
  EXPECT_NE(error("nan:x:3").find("AT must be a number"), std::string::npos);
  EXPECT_NE(error("block:left:1").find("expected block:FLOW:AT:SECONDS"), std::string::npos);
  EXPECT_NE(error("shake:1").find("unknown fault kind 'shake'"), std::string::npos);
  EXPECT_NE(error("knock:1:1,2").find("VX,VY,VZ"), std::string::npos);
  EXPECT_EQ(error("melt").rfind("--fault 'melt': ", 0), 0u);
}

// Under every kind of fault no sync group switches with a member missing: the run's own count is
// 0 and the switch records agree (an independent check of the same property).
TEST(Faults, NoSyncGroupSwitchesWithAMemberMissing) {
  const SkillModel& model = sync_model("simple");
  ASSERT_FALSE(model.sync_groups.empty());
  for (const std::string fault : {"block:left:1:6", "block:right:3:4", "freeze:right.z:2:150", "drop:left.z:2:80",
                                  "nan:2.5:40", "delay:right:4", "delay:left:10"}) {
    ReproduceConfig config;
    config.faults.push_back(parse_fault(fault, model.task));
    const ReproduceRun r = run("simple", config);
    EXPECT_EQ(r.sync_group_violations, 0) << fault;
    expect_members_switch_together(model, r);
  }
}

// A partner held still for good before the sync point: the flows stay in the MPs before the sync
// group, and once a flow has been there for the model's stall_after its status is `stalled`
// (within one tick); the group never switches without the partner.
TEST(Faults, BlockedPartnerMakesTheWaitingFlowStalled) {
  const SkillModel& model = sync_model("simple");
  ASSERT_GE(model.stall_after, kMinStallAfter);
  const int left = model.task.flow_index("left");
  ReproduceConfig config;
  config.faults.push_back(parse_fault("block:right:0:1000", model.task));
  const ReproduceRun r = run("simple", config);
  ASSERT_FALSE(std::isnan(r.stalled_at[left]))
      << "the left arm never stalled (stall_after " << model.stall_after << " s, run " << r.duration << " s)";
  const double waited = r.stalled_at[left] - r.stalled_since[left];
  EXPECT_GT(waited, model.stall_after);
  EXPECT_LE(waited, model.stall_after + 0.0101);  // the first tick after the limit (100 Hz)
  EXPECT_FALSE(r.outcome.success());
  EXPECT_EQ(r.sync_group_violations, 0);
  expect_members_switch_together(model, r);

  const ReproduceRun normal = run("simple", ReproduceConfig{});
  EXPECT_TRUE(normal.outcome.success()) << normal.outcome.reason;
  for (double s : normal.stalled_at) EXPECT_TRUE(std::isnan(s));
}

// The default limit: three times the longest time a member flow was in the MP before a joint
// switch in the demonstrations, at least kMinStallAfter; computed here from the sequence graphs'
// segments (the learner walks the labels).
TEST(Faults, DefaultStallAfterFollowsTheDemonstrations) {
  const DemoSet& set = teach_set("simple");
  const auto graphs = build_sequence_graphs(set);
  const SyncAnalysis analysis = find_sync_points(graphs, static_cast<int>(set.demos.size()), SyncConfig{});
  ASSERT_FALSE(analysis.groups.empty());
  double longest = 0.0;
  for (const auto& group : analysis.joint_switches)
    for (const JointSwitch& js : group)
      for (const auto& [id, sample] : js.members) {
        if (id.is_start()) continue;
        int found = 0;
        for (const SampleRange& r : graphs[id.flow].nodes[id.from].segments)
          if (r.demo == js.demo && r.end == sample) {
            longest = std::max(longest, set.demos[js.demo].t[sample] - set.demos[js.demo].t[r.begin]);
            ++found;
          }
        EXPECT_EQ(found, 1) << "demo " << js.demo << " sample " << sample;
      }
  EXPECT_GT(longest, 0.0);
  EXPECT_DOUBLE_EQ(default_stall_after(set, analysis), std::max(3.0 * longest, kMinStallAfter));
  EXPECT_DOUBLE_EQ(sync_model("simple").stall_after, default_stall_after(set, analysis));
  LearnerConfig given;
  given.stall_after = 2.5;
  EXPECT_EQ(learn(set, given).stall_after, 2.5);
}

}  // namespace
}  // namespace seqsync::eval
