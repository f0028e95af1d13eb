#include "seqsync/learn/learner.hpp"

#include <gtest/gtest.h>

#include "../test_util.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/learn/hierarchy.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync {
namespace {

DemoSet box_set(int demos = 6, double rate = 25.0) {
  KinematicTeacherConfig config;
  config.task = KinematicTask::box;
  config.demonstrations = demos;
  config.rate_hz = rate;
  return teach_kinematic(config);
}

int mp(const DemoSet& set, int flow, const std::string& name) {
  for (size_t i = 0; i < set.mp_names[flow].size(); ++i)
    if (set.mp_names[flow][i] == name) return static_cast<int>(i);
  return -1;
}

// Algorithm 3: for every demonstration and sync group, each member's data are those of the
// member that switches last. Here b always switches after a, so a learns from b's split.
TEST(Learner, SynchronisedTrainingDataIsTakenAtTheLatestMember) {
  std::vector<std::vector<std::string>> demos;
  for (int m = 0; m < 3; ++m) {
    const int s = 10 + 4 * m;
    demos.push_back({test::switch_at('X', 'Y', s, 40), test::switch_at('P', 'Q', s + 2, 40)});
  }
  const DemoSet set = test::labelled_set({"a", "b"}, demos);
  const auto graphs = build_sequence_graphs(set);
  const SyncAnalysis an = find_sync_points(graphs, 3, {});
  ASSERT_EQ(an.groups.size(), 1u);

  const NodeTrainingData a_sync = node_training_data(graphs[0], 0, graphs, &an);
  const NodeTrainingData b_sync = node_training_data(graphs[1], 0, graphs, &an);
  ASSERT_EQ(a_sync.ranges.size(), 6u);  // per demonstration: stay range, switch range
  for (size_t r = 0; r < a_sync.ranges.size(); ++r) {
    EXPECT_EQ(a_sync.ranges[r].demo, b_sync.ranges[r].demo);
    EXPECT_EQ(a_sync.ranges[r].begin, b_sync.ranges[r].begin);
    EXPECT_EQ(a_sync.ranges[r].end, b_sync.ranges[r].end);
    EXPECT_EQ(a_sync.classes[r], b_sync.classes[r]);
  }
  // The split is at b's (later) switch: sample s + 2.
  EXPECT_EQ(a_sync.ranges[0].end, 12);
  EXPECT_EQ(a_sync.ranges[1].begin, 12);
  EXPECT_EQ(a_sync.classes[0], kStay);
  EXPECT_EQ(a_sync.classes[1], 1);

  // Without synchronisation points each flow keeps its own split.
  const NodeTrainingData a_own = node_training_data(graphs[0], 0, graphs, nullptr);
  EXPECT_EQ(a_own.ranges[0].end, 10);
  EXPECT_EQ(a_own.ranges[1].begin, 10);
}

TEST(Learner, SyncMembersGetIdenticalClassifiers) {
  const DemoSet set = box_set();
  LearnerConfig config;
  const SkillModel model = learn(set, config);
  ASSERT_EQ(model.sync_groups.size(), 3u);
  // wam Push -> Lift and schunk Init -> Lift: one data set, one seed, one classifier.
  const TransitionClassifier& wam = model.flows[0].nodes[mp(set, 0, "Push")].classifier;
  const TransitionClassifier& schunk = model.flows[1].nodes[mp(set, 1, "Init")].classifier;
  ASSERT_EQ(wam.kind, ClassifierKind::svm);
  ASSERT_EQ(schunk.kind, ClassifierKind::svm);
  EXPECT_EQ(wam.sv, schunk.sv);
  EXPECT_EQ(wam.sv_coef, schunk.sv_coef);
  EXPECT_EQ(wam.rho, schunk.rho);
  // Terminal nodes never switch, explicitly.
  EXPECT_EQ(model.flows[0].nodes[mp(set, 0, "LetGo")].classifier.kind, ClassifierKind::terminal);
  EXPECT_EQ(model.flows[1].nodes[mp(set, 1, "LetGo")].classifier.kind, ClassifierKind::terminal);
}

// The kinematic teacher's recordings carry sensor noise (1 mm): a push would hide in it, so every
// occurrence's goal is its end point (settled_position, data/speed.hpp), and a node's goal their mean.
TEST(Learner, NoisyGoalsAreTheMeanSegmentEndPoints) {
  const DemoSet set = box_set(4);
  const SkillModel model = learn(set, LearnerConfig{});
  const auto graphs = build_sequence_graphs(set);
  for (size_t c = 0; c < graphs.size(); ++c) {
    const auto& controls = set.task.flows[c].controls;
    for (const auto& node : graphs[c].nodes) {
      // In the frame the model chose: the world, or relative to the box where the segment starts.
      const ModelNode& learned = model.flows[c].nodes[node.mp];
      const bool box_frame = learned.goal_frame == "box";
      EXPECT_TRUE(box_frame || learned.goal_frame == "world") << learned.goal_frame;
      Eigen::VectorXd expected = Eigen::VectorXd::Zero(3);
      for (const auto& s : node.segments)
        for (int j = 0; j < 3; ++j) {
          const double origin =
              box_frame ? set.demos[s.demo].F(set.task.feature_index(std::string("box.") + "xyz"[j]), s.begin) : 0.0;
          expected[j] += (set.demos[s.demo].F(controls[j], s.end - 1) - origin) / node.segments.size();
        }
      EXPECT_TRUE(learned.goal.isApprox(expected, 1e-12)) << learned.mp;
    }
  }
}

// The goal's frame by the Segmenter's rule: an MP that ends at the same place relative to an object
// that lies elsewhere in every demonstration gets the object's frame; one that ends at the same
// world place keeps the world's. Two demonstrations, hand h: A (rest), B ends 0.1 above the
// object, C ends at (1, 1, 1); the object lies at x = 0 in the first and at x = 0.4 in the second.
TEST(Learner, GoalFrameIsTheFrameWhereTheEndPointsAgree) {
  DemoSet set;
  set.task.name = "frames";
  set.task.rate_hz = 10.0;
  set.task.features = {"h.x", "h.y", "h.z", "obj.x", "obj.y", "obj.z"};
  set.task.flows = {{"h", {0, 1, 2}, {}}};
  set.mp_names.resize(1);
  for (int m = 0; m < 2; ++m) {
    const double ox = 0.4 * m;
    Demonstration d;
    d.name = "demo_" + std::to_string(m) + ".csv";
    const int n = 30;
    d.t = Eigen::VectorXd::LinSpaced(n, 0.0, (n - 1) * 0.1);
    d.F.setZero(6, n);
    d.labels.resize(1);
    for (int i = 0; i < n; ++i) {
      const char mp = i < 10 ? 'A' : i < 20 ? 'B' : 'C';
      d.labels[0].push_back(set.intern_mp(0, std::string(1, mp)));
      d.F(3, i) = ox;
      if (mp == 'B') d.F.block(0, i, 3, 1) << ox, 0.0, 0.1;
      if (mp == 'C') d.F.block(0, i, 3, 1) << 1.0, 1.0, 1.0;
    }
    set.demos.push_back(std::move(d));
  }
  const SkillModel model = learn(set, LearnerConfig{});
  const auto node = [&](const std::string& mp) -> const ModelNode& {
    for (const auto& n : model.flows[0].nodes)
      if (n.mp == mp) return n;
    throw std::runtime_error("no MP " + mp);
  };
  EXPECT_EQ(node("B").goal_frame, "obj");
  EXPECT_TRUE(node("B").goal.isApprox(Eigen::Vector3d(0.0, 0.0, 0.1), 1e-12));
  EXPECT_EQ(node("C").goal_frame, "world");
  EXPECT_TRUE(node("C").goal.isApprox(Eigen::Vector3d(1.0, 1.0, 1.0), 1e-12));
  // A rests at the origin in both: no frame explains it better than the world.
  EXPECT_EQ(node("A").goal_frame, "world");
}

TEST(Learner, ApproachesChooseTheirFeatures) {
  const DemoSet set = box_set(4);
  const int all = static_cast<int>(set.task.features.size());
  LearnerConfig config;
  config.classifier.type = ClassifierType::sparse_lr;

  config.approach = Approach::implicit;
  const SkillModel implicit = learn(set, config);
  EXPECT_TRUE(implicit.sync_groups.empty());
  EXPECT_EQ(static_cast<int>(implicit.flows[0].nodes[0].classifier.features.size()), all);

  config.approach = Approach::local;
  const SkillModel local = learn(set, config);
  // wam sees wam.x, wam.y, wam.z and wam.contact only.
  EXPECT_EQ(local.flows[0].nodes[0].classifier.features, (std::vector<int>{0, 1, 2, 9}));
  EXPECT_EQ(local.flows[1].nodes[0].classifier.features, (std::vector<int>{3, 4, 5, 10}));

  config.approach = Approach::mixed;
  const SkillModel mixed = learn(set, config);
  EXPECT_EQ(mixed.sync_groups.size(), 3u);
  // wam Init -> Push is not a sync transition: local; wam Push -> Lift is: global.
  EXPECT_EQ(mixed.flows[0].nodes[mp(set, 0, "Init")].classifier.features, (std::vector<int>{0, 1, 2, 9}));
  EXPECT_EQ(static_cast<int>(mixed.flows[0].nodes[mp(set, 0, "Push")].classifier.features.size()), all);
}

// A command (a gripper's open/close) is in the goal but read by no classifier, local or global:
// in closed loop it echoes the executor's own decision.
TEST(Learner, NoClassifierReadsACommand) {
  Task task;
  task.features = {"a.x", "a.grip", "b.x", "b.grip", "a.contact", "obj.x"};
  task.flows = {{"a", {0, 1}, {4}, {1}}, {"b", {2, 3}, {}, {3}}};
  EXPECT_EQ(classifier_features(task, 0, false), (std::vector<int>{0, 4}));
  EXPECT_EQ(classifier_features(task, 1, false), (std::vector<int>{2}));
  EXPECT_EQ(classifier_features(task, 0, true), (std::vector<int>{0, 2, 4, 5}));
  task.flows[0].commands.clear();
  task.flows[1].commands.clear();
  EXPECT_EQ(classifier_features(task, 0, false), (std::vector<int>{0, 1, 4}));
  EXPECT_EQ(classifier_features(task, 1, true), (std::vector<int>{0, 1, 2, 3, 4, 5}));
}

TEST(Learner, SameInputAndSeedGiveTheSameModelWhateverTheThreads) {
  const DemoSet set = box_set(4);
  for (ClassifierType type : {ClassifierType::svm, ClassifierType::sparse_lr}) {
    LearnerConfig config;
    config.classifier.type = type;
    config.threads = 1;
    const std::string one = model_to_json(learn(set, config));
    config.threads = 2;
    EXPECT_EQ(model_to_json(learn(set, config)), one);
    config.threads = 4;
    EXPECT_EQ(model_to_json(learn(set, config)), one);
  }
}

TEST(Learner, ProvenanceRecordsVersionHashAndDemonstrations) {
  const DemoSet set = box_set(3);
  const SkillModel model = learn(set, LearnerConfig{});
  EXPECT_EQ(model.provenance.demonstrations, 3);
  EXPECT_EQ(model.provenance.input_hash.size(), 16u);
  DemoSet changed = set;
  changed.demos[1].F(0, 5) += 1e-9;
  EXPECT_NE(learn(changed, LearnerConfig{}).provenance.input_hash, model.provenance.input_hash);
}

TEST(Learner, RefusesUnlabelledOrTooFewDemonstrations) {
  DemoSet set = box_set(2);
  DemoSet one = set;
  one.demos.pop_back();
  EXPECT_THROW(learn(one, LearnerConfig{}), InputError);
  set.demos[0].labels.clear();
  set.demos[1].labels.clear();
  EXPECT_THROW(learn(set, LearnerConfig{}), InputError);
  LearnerConfig bad;
  bad.classifier.folds = 1;
  EXPECT_THROW(learn(box_set(2), bad), ConfigError);
}

// Training data of a single class give an explicit constant classifier, not a silent
// one-class libsvm model.
TEST(Learner, SingleClassDataGiveAConstantClassifier) {
  Eigen::MatrixXd X = Eigen::MatrixXd::Random(2, 10);
  const std::vector<int> y(10, 1);
  const TransitionClassifier c = train_classifier(X, y, {0, 1}, ClassifierConfig{}, 1);
  EXPECT_EQ(c.kind, ClassifierKind::constant);
  EXPECT_EQ(c.constant_class, 1);
}

}  // namespace
}  // namespace seqsync

namespace seqsync {
namespace {

// One flow, one feature: X ramps 0 -> 1 over samples 0..9, rests at 1 (10..19), then Y starts
// (its first sample still at rest: the motion onset) and ramps up. The resting samples are
// indistinguishable from the switch state: labelled switch.
TEST(Learner, QuietTailBeforeASwitchIsLabelledSwitch) {
  DemoSet set = test::labelled_set({"a"}, {{test::switch_at('X', 'Y', 20, 30)}, {test::switch_at('X', 'Y', 20, 30)}});
  for (auto& d : set.demos)
    for (int i = 0; i < 30; ++i) d.F(0, i) = i < 10 ? i / 10.0 : i < 20 ? 1.0 : 1.0 + (i - 20) / 10.0;
  const auto graphs = build_sequence_graphs(set);
  const NodeTrainingData data = node_training_data(graphs[0], 0, graphs, nullptr);
  FeatureScaling spread;
  spread.mean = Eigen::VectorXd::Zero(1);
  spread.scale = Eigen::VectorXd::Ones(1);
  LearnerConfig config;
  config.quiet_tolerance = 0.05;
  const LabelledSamples s = node_samples(set, data, {0}, config, spread);
  ASSERT_EQ(s.y.size(), 60u);
  // Demo 0: samples 0..9 stay (moving), 10..19 switch (at rest where it switches; sample 10 is
  // exactly 1.0), 20..29 switch (the next MP).
  for (int i = 0; i < 10; ++i) EXPECT_EQ(s.y[i], kStay) << i;
  for (int i = 10; i < 30; ++i) EXPECT_EQ(s.y[i], 1) << i;
  // Off: the thesis's labelling.
  config.quiet_tolerance = 0.0;
  const LabelledSamples plain = node_samples(set, data, {0}, config, spread);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(plain.y[i], kStay) << i;
}

// MP speeds, worked by hand: one flow, dt = 0.1 s. X ramps at 0.2 m/s (demo 0) and 0.3 m/s
// (demo 1), then rests; Y ramps at 1.0 and 2.0 m/s; Z holds still. A local linear fit of a ramp
// has the ramp's slope, so the peaks are the ramp speeds; X's median of two is their mean, Y's the
// same, Z (at rest) gets the floor kMinMpSpeed.
TEST(Learner, MpSpeedIsTheMedianPeakSpeedOfItsSegments) {
  DemoSet set = test::labelled_set({"a"}, {{std::string(20, 'X') + std::string(10, 'Y') + std::string(10, 'Z')},
                                           {std::string(20, 'X') + std::string(10, 'Y') + std::string(10, 'Z')}});
  const double vx[2] = {0.2, 0.3}, vy[2] = {1.0, 2.0};
  for (int m = 0; m < 2; ++m) {
    Demonstration& d = set.demos[static_cast<size_t>(m)];
    double x = 0.0;
    for (int i = 0; i < 40; ++i) {
      d.F(0, i) = x;
      const double v = i < 10 ? vx[m] : i < 20 ? 0.0 : i < 30 ? vy[m] : 0.0;
      if (i + 1 < 40 && !(i >= 29)) x += v * 0.1;
    }
  }
  const auto graphs = build_sequence_graphs(set);
  const auto& g = graphs[0];
  auto node = [&](const std::string& mp) -> const SequenceNode& {
    for (size_t k = 0; k < g.mp_names.size(); ++k)
      if (g.mp_names[k] == mp) return g.nodes[k];
    throw std::runtime_error("no MP " + mp);
  };
  EXPECT_NEAR(estimate_speed(set, g, node("X")), 0.25, 1e-9);
  EXPECT_NEAR(estimate_speed(set, g, node("Y")), 1.5, 1e-9);
  EXPECT_EQ(estimate_speed(set, g, node("Z")), kMinMpSpeed);
  // The model carries them; reproduce drives the attractors with them.
  const SkillModel model = learn(set, LearnerConfig{});
  EXPECT_NEAR(model.flows[0].nodes[static_cast<size_t>(model.flows[0].node_index("Y"))].max_speed, 1.5, 1e-9);
}

// Variable order: demo 0 switches from the start state after resting there; demo 1 rests in the
// same state and only switches later, elsewhere. Demo 1's stay samples at the start state are
// dropped: switching there was demonstrated.
TEST(Learner, StaySamplesWhereAnotherDemonstrationSwitchedAreDropped) {
  DemoSet set = test::labelled_set({"a"}, {{test::switch_at('X', 'Y', 10, 20)}, {test::switch_at('X', 'Y', 15, 25)}});
  for (int i = 0; i < 20; ++i) set.demos[0].F(0, i) = i < 10 ? 0.0 : (i - 10) / 10.0;  // rest at 0, then Y moves
  for (int i = 0; i < 25; ++i)
    set.demos[1].F(0, i) = i < 10 ? 0.0 : i < 15 ? -(i - 9) / 10.0 : -0.5;  // rest at 0, drift, Y
  const auto graphs = build_sequence_graphs(set);
  const NodeTrainingData data = node_training_data(graphs[0], 0, graphs, nullptr);
  FeatureScaling spread;
  spread.mean = Eigen::VectorXd::Zero(1);
  spread.scale = Eigen::VectorXd::Ones(1);
  LearnerConfig config;
  const LabelledSamples s = node_samples(set, data, {0}, config, spread);
  // Demo 0 keeps all 20 samples (0..9 now switch); demo 1 loses its 10 resting samples at 0.
  EXPECT_EQ(s.y.size(), 20u + 15u);
  int stay_at_zero = 0;
  for (size_t i = 0; i < s.y.size(); ++i)
    if (s.y[i] == kStay && s.X(0, static_cast<Eigen::Index>(i)) == 0.0) ++stay_at_zero;
  // Only demo 0's first sample: a segment's first sample always stays (entering an MP is not a
  // reason to leave it at once), and a demonstration's own quiet tail does not drop its samples.
  EXPECT_EQ(stay_at_zero, 1);
  EXPECT_EQ(s.y[0], kStay);
}

// A loop X Y X Y: the data after X -> Y (an edge that closes a loop) are only its quiet head, the
// state at the switch, not the whole Y segment (which covers X's ground backwards).
TEST(Learner, SwitchDataOfALoopIsTheStateAtTheSwitch) {
  // Feature: X ramps 0 -> 1 (samples 0..9), Y ramps back 1 -> 0 (10..19, its first 3 samples still
  // at 1), X again (20..29), Y (30..39).
  DemoSet set = test::labelled_set(
      {"a"}, {{std::string(10, 'X') + std::string(10, 'Y') + std::string(10, 'X') + std::string(10, 'Y')},
              {std::string(10, 'X') + std::string(10, 'Y') + std::string(10, 'X') + std::string(10, 'Y')}});
  for (auto& d : set.demos)
    for (int i = 0; i < 40; ++i) {
      const int k = i % 20;
      d.F(0, i) = k < 10 ? k / 9.0 : k < 13 ? 1.0 : 1.0 - (k - 12) / 7.0;
    }
  const auto graphs = build_sequence_graphs(set);
  const NodeTrainingData data = node_training_data(graphs[0], 0, graphs, nullptr);
  ASSERT_EQ(data.quiet_head.size(), data.ranges.size());
  FeatureScaling spread;
  spread.mean = Eigen::VectorXd::Zero(1);
  spread.scale = Eigen::VectorXd::Ones(1);
  LearnerConfig config;
  const LabelledSamples s = node_samples(set, data, {0}, config, spread);
  // Per X segment (2 per demonstration, 4 in all): 9 stay samples (its last, at 1.0, is the quiet
  // tail: switch) and the switch data of Y's quiet head, its 3 samples still at 1.0: 4 switch.
  int stay = 0, sw = 0;
  for (size_t i = 0; i < s.y.size(); ++i) {
    if (s.y[i] == kStay) {
      ++stay;
      EXPECT_LT(s.X(0, static_cast<Eigen::Index>(i)), 1.0);
    } else {
      ++sw;
      EXPECT_DOUBLE_EQ(s.X(0, static_cast<Eigen::Index>(i)), 1.0);
    }
  }
  EXPECT_EQ(stay, 4 * 9);
  EXPECT_EQ(sw, 4 * 4);
}

// The noise estimate: successive differences of +-e alternating noise on a constant are 2e; the
// median absolute difference 2e scaled by 1.4826 / sqrt(2).
TEST(Learner, NoiseLevelsFromSuccessiveDifferences) {
  DemoSet set = test::labelled_set({"a", "b"}, {{"XXXXXXXX", "PPPPPPPP"}});
  for (int i = 0; i < 8; ++i) {
    set.demos[0].F(0, i) = (i % 2 == 0 ? 0.001 : -0.001);
    set.demos[0].F(1, i) = 0.5 * i;  // a steady ramp: differences 0.5
  }
  const Eigen::VectorXd noise = noise_levels(set);
  EXPECT_NEAR(noise[0], 0.002 * 1.4826 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(noise[1], 0.5 * 1.4826 / std::sqrt(2.0), 1e-12);
}

// With the noise given, a quiet tail survives noise larger than the set-relative tolerance.
TEST(Learner, QuietTailToleratesSensorNoise) {
  DemoSet set = test::labelled_set({"a"}, {{test::switch_at('X', 'Y', 20, 30)}, {test::switch_at('X', 'Y', 20, 30)}});
  for (auto& d : set.demos)
    for (int i = 0; i < 30; ++i)
      d.F(0, i) = (i < 10 ? i / 10.0 : i < 20 ? 1.0 : 1.0 + (i - 20) / 10.0) + (i % 2 == 0 ? 0.004 : -0.004);
  const auto graphs = build_sequence_graphs(set);
  const NodeTrainingData data = node_training_data(graphs[0], 0, graphs, nullptr);
  FeatureScaling spread;
  spread.mean = Eigen::VectorXd::Zero(1);
  spread.scale = Eigen::VectorXd::Constant(1, 0.1);  // tolerance 0.05 x 0.1 = 0.005 < the 0.008 jitter
  LearnerConfig config;
  const LabelledSamples without = node_samples(set, data, {0}, config, spread);
  int tail_without = 0;
  for (int i = 0; i < 20; ++i) tail_without += without.y[i] != kStay ? 1 : 0;
  EXPECT_LE(tail_without, 1);
  const Eigen::VectorXd noise = Eigen::VectorXd::Constant(1, 0.004);  // 6 x 0.004 = 0.024 > 0.008
  const LabelledSamples with = node_samples(set, data, {0}, config, spread, &noise);
  for (int i = 10; i < 20; ++i) EXPECT_EQ(with.y[i], 1) << i;
  for (int i = 0; i < 9; ++i) EXPECT_EQ(with.y[i], kStay) << i;
}

// Every approach's name parses back to it, and the choices list them all.
TEST(Learner, ApproachNamesRoundTrip) {
  EXPECT_EQ(all_approaches().size(), 6u);
  for (Approach a : all_approaches()) {
    Approach back = Approach::sync;
    ASSERT_TRUE(parse_approach(to_string(a), back)) << to_string(a);
    EXPECT_EQ(back, a);
  }
  EXPECT_EQ(approach_choices(), "sync, implicit, local, mixed, hierarchical, combination");
  Approach unused;
  EXPECT_FALSE(parse_approach("hierarchy", unused));
}

// The hierarchical approach: the flows' own nodes are terminal; one higher-level node per phase of
// the phase graph with its successors; each flow's MP in a phase is trained exactly when the flow
// switched from it inside the phase, and then reads the global state (as the implicit approach).
TEST(Learner, HierarchicalLearnsPhasesAndTheirLowerLevel) {
  const DemoSet set = box_set(4);
  LearnerConfig config;
  config.approach = Approach::hierarchical;
  config.classifier.type = ClassifierType::sparse_lr;
  const SkillModel model = learn(set, config);
  for (const ModelFlow& f : model.flows)
    for (const ModelNode& n : f.nodes) EXPECT_EQ(n.classifier.kind, ClassifierKind::terminal) << f.name << n.mp;
  const PhaseGraph g = build_phase_graph(set);
  ASSERT_EQ(model.phases.size(), g.phases.size());
  int trained = 0;
  for (size_t p = 0; p < g.phases.size(); ++p) {
    const PhaseNode& phase = model.phases[p];
    EXPECT_EQ(phase.successors, g.successors[p]);
    EXPECT_EQ(is_trained(phase.classifier.kind) || phase.classifier.kind == ClassifierKind::constant,
              !phase.successors.empty());
    for (size_t c = 0; c < model.flows.size(); ++c) {
      EXPECT_EQ(phase.flows[c].entry, g.phases[p].entry[c]);
      ASSERT_EQ(phase.flows[c].mps.size(), g.phases[p].mps[c].size());
      for (const PhaseMp& m : phase.flows[c].mps) {
        EXPECT_EQ(m.classifier.kind == ClassifierKind::terminal, m.successors.empty());
        if (m.successors.empty()) continue;
        ++trained;
        EXPECT_EQ(m.classifier.features.size(), set.task.features.size());
        // Independently of the learner: the flow did enter each successor from m inside the phase.
        for (int to : m.successors) {
          bool seen = false;
          for (const SampleRange& s : g.phases[p].stretches)
            for (int i = s.begin + 1; i < s.end && !seen; ++i)
              seen = set.demos[s.demo].labels[c][i] == to && set.demos[s.demo].labels[c][i - 1] == m.mp;
          const bool at_begin = [&] {
            for (const SampleRange& s : g.phases[p].stretches)
              if (s.begin > 0 && set.demos[s.demo].labels[c][s.begin] == to &&
                  set.demos[s.demo].labels[c][s.begin - 1] == m.mp)
                return true;
            return false;
          }();
          EXPECT_TRUE(seen || at_begin) << "phase " << p << " flow " << c << " " << m.mp << " -> " << to;
        }
      }
    }
  }
  EXPECT_GE(trained, 4);              // at least Lift -> MoveLeft of both flows, and more
  EXPECT_EQ(model.phase_initial, 0);  // every demonstration starts touching nothing
}

}  // namespace
}  // namespace seqsync
