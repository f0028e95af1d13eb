#include "seqsync/execute/executor.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <thread>
#include <vector>

#include "../../bench/malloc_counter.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync {
namespace {

// A hand-made classifier over one feature: switch to successor 1 when x[feature] > 0.5.
TransitionClassifier threshold_classifier(int feature) {
  TransitionClassifier c;
  c.kind = ClassifierKind::sparse_lr;
  c.features = {feature};
  c.mean = Eigen::VectorXd::Zero(1);
  c.scale = Eigen::VectorXd::Ones(1);
  c.labels = {1, kStay};
  c.w = Eigen::MatrixXd::Ones(1, 1);
  c.bias_w = Eigen::VectorXd::Constant(1, -0.5);
  return c;
}

// Two flows a, b: X -> Y and P -> Q, each triggered by its own feature (a.go, b.go), in one
// sync group. Y and Q are terminal.
SkillModel two_flow_model(bool joint_gate) {
  SkillModel m;
  m.task.name = "gate";
  m.task.rate_hz = 10;
  m.task.features = {"a.go", "b.go"};
  m.task.flows = {{"a", {0}, {}}, {"b", {1}, {}}};
  m.joint_gate = joint_gate;
  for (int c = 0; c < 2; ++c) {
    ModelFlow f;
    f.name = m.task.flows[c].name;
    ModelNode from, to;
    from.mp = c == 0 ? "X" : "P";
    to.mp = c == 0 ? "Y" : "Q";
    from.goal = to.goal = Eigen::VectorXd::Zero(1);
    from.successors = {1};
    from.classifier = threshold_classifier(c);
    from.initial_count = 1;
    f.nodes = {from, to};
    m.flows.push_back(f);
  }
  m.sync_groups = {{{0, 0, 1}, {1, 0, 1}}};
  return m;
}

struct Tick {
  double t, a, b;
};

TEST(Executor, SyncGroupMembersSwitchTogether) {
  const SkillModel m = two_flow_model(true);
  ExecutorState s(m);
  double x[2] = {0, 0};
  ASSERT_EQ(step(m, s, 0.0, x, 2), StepResult::ok);  // both start
  EXPECT_EQ(s.flows[0].node, 0);
  EXPECT_EQ(s.flows[1].node, 0);
  EXPECT_TRUE(s.flows[0].switched);
  // a wants to switch, b does not: a waits.
  x[0] = 1;
  ASSERT_EQ(step(m, s, 0.1, x, 2), StepResult::ok);
  EXPECT_EQ(s.flows[0].node, 0);
  EXPECT_EQ(s.flows[0].status, FlowStatus::waiting);
  EXPECT_EQ(s.flows[1].status, FlowStatus::running);
  EXPECT_EQ(s.num_fired, 0);
  EXPECT_NEAR(s.flows[0].time_in_node, 0.1, 1e-12);
  // Both want to: both switch on this tick, one sync event.
  x[1] = 1;
  ASSERT_EQ(step(m, s, 0.2, x, 2), StepResult::ok);
  EXPECT_EQ(s.flows[0].node, 1);
  EXPECT_EQ(s.flows[1].node, 1);
  EXPECT_TRUE(s.flows[0].switched && s.flows[1].switched);
  ASSERT_EQ(s.num_fired, 1);
  EXPECT_EQ(s.fired_groups[0], 0);
  EXPECT_EQ(s.flows[0].status, FlowStatus::running);
}

// A looped task: both flows stroke X <-> Y (a) and P <-> Q (b), each switch triggered by its own
// feature crossing 0.5 (up: forward, down: back), every stroke transition in a sync group. b is
// one tick late every time: each of the three strokes fires its group once, both on one tick.
TEST(Executor, LoopedSyncGroupsFireAtEveryOccurrence) {
  SkillModel m = two_flow_model(true);
  for (int c = 0; c < 2; ++c) {
    ModelNode& back = m.flows[c].nodes[1];
    back.successors = {0};
    back.classifier = threshold_classifier(c);
    back.classifier.w(0, 0) = -1.0;  // switch when the feature drops below 0.5
    back.classifier.bias_w[0] = 0.5;
    m.flows[c].transitions = {{{c, 0, 1}, 1, 1.0, 2}, {{c, 1, 0}, 1, 2.0, 2}};
  }
  m.sync_groups = {{{0, 0, 1}, {1, 0, 1}}, {{0, 1, 0}, {1, 1, 0}}};
  ExecutorState s(m);
  const double a[] = {0, 1, 1, 0, 0, 1, 1, 1};
  const double b[] = {0, 0, 1, 1, 0, 0, 1, 1};
  std::vector<std::pair<double, int>> fired;
  for (int k = 0; k < 8; ++k) {
    const double x[2] = {a[k], b[k]};
    ASSERT_EQ(step(m, s, 0.1 * k, x, 2), StepResult::ok);
    EXPECT_EQ(s.flows[0].node, s.flows[1].node) << k;
    for (int g = 0; g < s.num_fired; ++g) fired.emplace_back(0.1 * k, s.fired_groups[g]);
  }
  ASSERT_EQ(fired.size(), 3u);
  EXPECT_EQ(fired[0].second, 0);
  EXPECT_NEAR(fired[0].first, 0.2, 1e-12);
  EXPECT_EQ(fired[1].second, 1);
  EXPECT_NEAR(fired[1].first, 0.4, 1e-12);
  EXPECT_EQ(fired[2].second, 0);
  EXPECT_NEAR(fired[2].first, 0.6, 1e-12);
  EXPECT_EQ(s.counts[0](0, 1), 2);
  EXPECT_EQ(s.counts[1](1, 0), 1);
}

// A group with two alternative entries of flow a into Y (from X, the main path, or from O, an
// optional MP): a flow coming from O is gated by the same group and switches with b.
TEST(Executor, AlternativeEntriesOfOneGroupGateWhicheverIsTaken) {
  SkillModel m = two_flow_model(true);
  ModelFlow& a = m.flows[0];
  ModelNode o = a.nodes[0];
  o.mp = "O";
  a.nodes.push_back(o);  // node 2: O -> Y on a.go, like X
  a.nodes[0].initial_count = 0;
  a.initial_node = 2;
  m.sync_groups = {{{0, 0, 1}, {0, 2, 1}, {1, 0, 1}}};
  ExecutorState s(m);
  double x[2] = {0, 0};
  step(m, s, 0.0, x, 2);
  ASSERT_EQ(s.flows[0].node, 2);
  x[0] = 1;
  step(m, s, 0.1, x, 2);
  EXPECT_EQ(s.flows[0].node, 2);
  EXPECT_EQ(s.flows[0].status, FlowStatus::waiting);
  x[1] = 1;
  step(m, s, 0.2, x, 2);
  EXPECT_EQ(s.flows[0].node, 1);
  EXPECT_EQ(s.flows[1].node, 1);
  EXPECT_EQ(s.flows[0].previous, 2);
  ASSERT_EQ(s.num_fired, 1);
  EXPECT_EQ(s.fired_groups[0], 0);
}

TEST(Executor, GroupFiresOnlyWhenAllMembersVoteOnTheSameTick) {
  const SkillModel m = two_flow_model(true);
  ExecutorState s(m);
  const Tick ticks[] = {{0.0, 0, 0}, {0.1, 1, 0}, {0.2, 0, 1}, {0.3, 0, 0}};
  for (const Tick& k : ticks) {
    const double x[2] = {k.a, k.b};
    step(m, s, k.t, x, 2);
    EXPECT_EQ(s.flows[0].node, 0) << k.t;
    EXPECT_EQ(s.flows[1].node, 0) << k.t;
  }
  // a stays latched on its gated transition while it waits.
  EXPECT_EQ(s.flows[0].status, FlowStatus::waiting);
  EXPECT_EQ(s.flows[1].status, FlowStatus::waiting);
}

TEST(Executor, WithoutTheGateFlowsSwitchIndependently) {
  const SkillModel m = two_flow_model(false);
  ExecutorState s(m);
  double x[2] = {0, 0};
  step(m, s, 0.0, x, 2);
  x[0] = 1;
  step(m, s, 0.1, x, 2);
  EXPECT_EQ(s.flows[0].node, 1);
  EXPECT_EQ(s.flows[1].node, 0);
  EXPECT_EQ(s.num_fired, 0);
  x[1] = 1;
  step(m, s, 0.2, x, 2);
  EXPECT_EQ(s.flows[1].node, 1);
  EXPECT_EQ(s.num_fired, 0);  // members switched on different ticks: no sync event
}

TEST(Executor, WithoutTheGateSimultaneousSwitchesAreReported) {
  const SkillModel m = two_flow_model(false);
  ExecutorState s(m);
  double x[2] = {0, 0};
  step(m, s, 0.0, x, 2);
  x[0] = x[1] = 1;
  step(m, s, 0.1, x, 2);
  EXPECT_EQ(s.num_fired, 1);
}

TEST(Executor, WaitingFlowTakesNoOtherSuccessor) {
  // a: X has two successors, Y (gated with b) and Z (free). Once a latched on Y it never takes Z.
  SkillModel m = two_flow_model(true);
  m.task.features = {"a.go", "b.go", "a.other"};
  ModelNode z;
  z.mp = "Z";
  z.goal = Eigen::VectorXd::Zero(1);
  m.flows[0].nodes.push_back(z);
  // X's classifier: class 1 (Y) when a.go > 0.5, class 2 (Z) when a.other > 0.5 (3-class LR).
  TransitionClassifier& c = m.flows[0].nodes[0].classifier;
  c.features = {0, 2};
  c.mean = Eigen::VectorXd::Zero(2);
  c.scale = Eigen::VectorXd::Ones(2);
  c.labels = {kStay, 1, 2};
  c.w.resize(3, 2);
  c.w << 0, 0, 1, 0, 0, 1;
  c.bias_w = Eigen::Vector3d(0.5, 0.0, 0.0);
  m.flows[0].nodes[0].successors = {1, 2};
  ExecutorState s(m);
  double x[3] = {0, 0, 0};
  step(m, s, 0.0, x, 3);
  x[0] = 1;  // -> Y, gated: wait
  step(m, s, 0.1, x, 3);
  EXPECT_EQ(s.flows[0].status, FlowStatus::waiting);
  x[0] = 0;
  x[2] = 2;  // now the classifier says Z
  step(m, s, 0.2, x, 3);
  EXPECT_EQ(s.flows[0].node, 0);
  EXPECT_EQ(s.flows[0].status, FlowStatus::waiting);
  // Without any latch, Z is free and taken at once.
  reset(m, s);
  x[0] = 0;
  step(m, s, 0.0, x, 3);
  step(m, s, 0.1, x, 3);
  EXPECT_EQ(s.flows[0].node, 2);
}

// b's P -> Q must come at least 0.2 s after a's X -> Y (an order constraint, no sync group).
SkillModel ordered_model() {
  SkillModel m = two_flow_model(false);
  m.sync_groups.clear();
  OrderConstraint c;
  c.before = {0, 0, 1};
  c.after = {1, 0, 1};
  c.min_lag = 0.2;
  c.support = 1.0;
  c.demonstrations = 4;
  m.order_constraints = {c};
  return m;
}

TEST(Executor, OrderConstraintHoldsAFlowUntilTheEarlierTransition) {
  const SkillModel m = ordered_model();
  ExecutorState s(m);
  double x[2] = {0, 0};
  step(m, s, 0.0, x, 2);
  x[1] = 1;  // b wants to switch before a did: it waits
  step(m, s, 0.1, x, 2);
  EXPECT_EQ(s.flows[1].node, 0);
  EXPECT_EQ(s.flows[1].status, FlowStatus::waiting);
  x[1] = 0;  // the decision is latched: b goes once allowed, whatever it says meanwhile
  x[0] = 1;  // a switches at 0.2
  step(m, s, 0.2, x, 2);
  EXPECT_EQ(s.flows[0].node, 1);
  EXPECT_EQ(s.flows[1].status, FlowStatus::waiting);
  step(m, s, 0.3, x, 2);  // 0.1 s after a: too soon
  EXPECT_EQ(s.flows[1].node, 0);
  step(m, s, 0.4, x, 2);  // 0.2 s after a: now
  EXPECT_EQ(s.flows[1].node, 1);
  EXPECT_TRUE(s.flows[1].switched);
  EXPECT_EQ(s.flows[1].status, FlowStatus::running);
  // After a reset the earlier transition has not happened in the new run.
  reset(m, s);
  x[0] = 0;
  x[1] = 1;
  step(m, s, 0.0, x, 2);
  step(m, s, 1.0, x, 2);
  EXPECT_EQ(s.flows[1].status, FlowStatus::waiting);
}

TEST(Executor, OrderConstraintLetsTheLaterFlowGoWhenTheOrderHolds) {
  const SkillModel m = ordered_model();
  ExecutorState s(m);
  double x[2] = {1, 0};
  step(m, s, 0.0, x, 2);
  step(m, s, 0.1, x, 2);  // a goes first
  EXPECT_EQ(s.flows[0].node, 1);
  x[1] = 1;
  step(m, s, 0.5, x, 2);  // b decides 0.4 s later: nothing to wait for
  EXPECT_EQ(s.flows[1].node, 1);
  // The same model without its constraint: b goes at once, before a.
  SkillModel free = m;
  free.order_constraints.clear();
  ExecutorState f(free);
  double y[2] = {0, 1};
  step(free, f, 0.0, y, 2);
  step(free, f, 0.1, y, 2);
  EXPECT_EQ(f.flows[1].node, 1);
  EXPECT_EQ(f.flows[0].node, 0);
}

// An order constraint on a gated member: the group fires only when the constraint allows it.
TEST(Executor, OrderConstraintHoldsASyncGroup) {
  // Three flows: a, b in a sync group (X -> Y, P -> Q); c's U -> V must come first.
  SkillModel m = two_flow_model(true);
  m.task.features = {"a.go", "b.go", "c.go"};
  m.task.flows.push_back({"c", {2}, {}});
  ModelFlow c = m.flows[0];
  c.name = "c";
  c.nodes[0].mp = "U";
  c.nodes[1].mp = "V";
  c.nodes[0].classifier = threshold_classifier(2);
  m.flows.push_back(c);
  OrderConstraint oc;
  oc.before = {2, 0, 1};
  oc.after = {0, 0, 1};
  oc.support = 1.0;
  m.order_constraints = {oc};
  ExecutorState s(m);
  double x[3] = {0, 0, 0};
  step(m, s, 0.0, x, 3);
  x[0] = x[1] = 1;  // both members vote, but a must wait for c
  step(m, s, 0.1, x, 3);
  EXPECT_EQ(s.flows[0].node, 0);
  EXPECT_EQ(s.flows[1].node, 0);
  EXPECT_EQ(s.num_fired, 0);
  x[2] = 1;  // c goes at 0.2; the group fires on the next tick
  step(m, s, 0.2, x, 3);
  EXPECT_EQ(s.flows[2].node, 1);
  EXPECT_EQ(s.flows[0].node, 0);
  step(m, s, 0.3, x, 3);
  EXPECT_EQ(s.flows[0].node, 1);
  EXPECT_EQ(s.flows[1].node, 1);
  EXPECT_EQ(s.num_fired, 1);
}

TEST(Executor, FlowsStartAtTheirStartTimes) {
  const SkillModel m = two_flow_model(true);
  ExecutorState s(m);
  reset(m, s, {0.0, 0.25});
  const double x[2] = {0, 0};
  step(m, s, 0.0, x, 2);
  EXPECT_EQ(s.flows[0].node, 0);
  EXPECT_EQ(s.flows[1].node, -1);
  EXPECT_EQ(s.flows[1].status, FlowStatus::not_started);
  step(m, s, 0.2, x, 2);
  EXPECT_EQ(s.flows[1].node, -1);
  step(m, s, 0.3, x, 2);
  EXPECT_EQ(s.flows[1].node, 0);
  EXPECT_TRUE(s.flows[1].switched);
  EXPECT_DOUBLE_EQ(s.flows[1].entered_at, 0.3);
}

TEST(Executor, NonFiniteInputIsRejectedAndMpsAreHeld) {
  const SkillModel m = two_flow_model(false);
  ExecutorState s(m);
  double x[2] = {0, 0};
  step(m, s, 0.0, x, 2);
  x[0] = std::nan("");
  x[1] = 1;
  EXPECT_EQ(step(m, s, 0.1, x, 2), StepResult::input_rejected);
  EXPECT_EQ(s.flows[0].node, 0);
  EXPECT_EQ(s.flows[1].node, 0);
  EXPECT_EQ(s.flows[0].status, FlowStatus::rejected);
  x[0] = INFINITY;
  EXPECT_EQ(step(m, s, 0.2, x, 2), StepResult::input_rejected);
  EXPECT_EQ(step(m, s, NAN, x, 2), StepResult::input_rejected);
  x[0] = 0;
  EXPECT_EQ(step(m, s, 0.3, x, 2), StepResult::ok);
  EXPECT_EQ(s.flows[0].status, FlowStatus::running);
  EXPECT_EQ(s.flows[1].node, 1);
  EXPECT_EQ(step(m, s, 0.4, x, 1), StepResult::wrong_size);
  EXPECT_EQ(step(m, s, 0.4, nullptr, 2), StepResult::wrong_size);
  EXPECT_EQ(step(m, s, 0.3, x, 2), StepResult::time_not_increasing);
}

// ---- learned models ----

DemoSet box_set(int demos, std::uint64_t seed = 1) {
  KinematicTeacherConfig config;
  config.task = KinematicTask::box;
  config.demonstrations = demos;
  config.rate_hz = 50;
  config.seed = seed;
  return teach_kinematic(config);
}

// The MP sequence of flow c in a labelled demonstration.
std::vector<int> label_sequence(const Demonstration& d, int c) {
  std::vector<int> seq;
  for (int id : d.labels[c])
    if (seq.empty() || seq.back() != id) seq.push_back(id);
  return seq;
}

// Replaying every training demonstration with the sync model reproduces its MP order in every
// flow, and every sync event switches all its members on the same sample.
void expect_replay_reproduces(const DemoSet& set, const SkillModel& model) {
  for (const Demonstration& d : set.demos) {
    ExecutorState s(model);
    std::vector<std::vector<int>> seq(model.flows.size());
    int events = 0;
    for (int i = 0; i < d.num_samples(); ++i) {
      ASSERT_EQ(step(model, s, d.t[i], d.F.col(i).data(), static_cast<int>(d.F.rows())), StepResult::ok);
      for (size_t c = 0; c < model.flows.size(); ++c)
        if (s.flows[c].switched) seq[c].push_back(s.flows[c].node);
      for (int k = 0; k < s.num_fired; ++k) {
        ++events;
        for (const TransitionId& id : model.sync_groups[s.fired_groups[k]]) {
          EXPECT_TRUE(s.flows[id.flow].switched) << d.name << " sample " << i;
          EXPECT_EQ(s.flows[id.flow].node, id.to);
        }
      }
    }
    for (size_t c = 0; c < model.flows.size(); ++c)
      EXPECT_EQ(seq[c], label_sequence(d, static_cast<int>(c))) << d.name << " flow " << model.flows[c].name;
    EXPECT_EQ(events, static_cast<int>(model.sync_groups.size())) << d.name;
  }
}

TEST(Executor, ReplayOfTrainingDemonstrationsReproducesTheirOrder) {
  const DemoSet set = box_set(6);
  for (ClassifierType type : {ClassifierType::svm, ClassifierType::sparse_lr, ClassifierType::progress}) {
    LearnerConfig config;
    config.classifier.type = type;
    const SkillModel model = learn(set, config);
    ASSERT_EQ(model.sync_groups.size(), 3u);
    expect_replay_reproduces(set, model);
  }
}

TEST(Executor, ReplayReproducesTheSimpleTask) {
  KinematicTeacherConfig tc;
  tc.task = KinematicTask::simple;
  tc.demonstrations = 6;
  tc.rate_hz = 50;
  const DemoSet set = teach_kinematic(tc);
  const SkillModel model = learn(set, LearnerConfig{});
  ASSERT_EQ(model.sync_groups.size(), 1u);
  expect_replay_reproduces(set, model);
}

// The combination baseline reproduces its training demonstrations too (it switches the flows of
// one observed change of combination on one tick), and it starts all flows together.
TEST(Executor, CombinationReplayReproducesTheOrder) {
  const DemoSet set = box_set(6);
  LearnerConfig config;
  config.approach = Approach::combination;
  const SkillModel model = learn(set, config);
  ASSERT_TRUE(model.sync_groups.empty());
  ASSERT_GE(model.combinations.size(), 5u);
  expect_replay_reproduces(set, model);
  ExecutorState s(model);
  reset(model, s, {0.0, 1.0});
  const Demonstration& d = set.demos[0];
  step(model, s, d.t[0], d.F.col(0).data(), static_cast<int>(d.F.rows()));
  EXPECT_EQ(s.flows[0].node, 0);
  EXPECT_EQ(s.flows[1].node, 0);  // started with flow 0 despite the requested offset
}

// A hand-made hierarchical model: flows a (X, Y, Z) and b (P, Q), features a.go, b.go, next.
// Phase 0: a enters X, X -> Y on a.go; b enters P, P -> Q on b.go; on `next` the phase switches to
// phase 1, where a enters Z and b enters Q; nothing switches there.
SkillModel phase_model() {
  SkillModel m;
  m.task.name = "phases";
  m.task.rate_hz = 10;
  m.task.features = {"a.go", "b.go", "next"};
  m.task.flows = {{"a", {0}, {}}, {"b", {1}, {}}};
  m.approach = Approach::hierarchical;
  const std::vector<std::vector<std::string>> mps = {{"X", "Y", "Z"}, {"P", "Q"}};
  for (int c = 0; c < 2; ++c) {
    ModelFlow f;
    f.name = m.task.flows[c].name;
    for (const std::string& name : mps[c]) {
      ModelNode node;
      node.mp = name;
      node.goal = Eigen::VectorXd::Zero(1);
      f.nodes.push_back(node);
    }
    m.flows.push_back(f);
  }
  PhaseNode first, second;
  first.successors = {1};
  first.classifier = threshold_classifier(2);
  first.initial_count = 1;
  PhaseMp x{0, {1}, threshold_classifier(0)}, y{1, {}, {}}, p{0, {1}, threshold_classifier(1)}, q{1, {}, {}};
  first.flows = {{0, {x, y}}, {0, {p, q}}};
  second.flows = {{2, {PhaseMp{2, {}, {}}}}, {1, {q}}};
  m.phases = {first, second};
  return m;
}

// Within a phase each flow switches on its own classifier, alone; a phase switch puts every flow
// into the new phase's entry MP (a flow already there does not switch).
TEST(Executor, HierarchicalFlowsSwitchAloneWithinAPhaseAndEnterOnAPhaseSwitch) {
  const SkillModel m = phase_model();
  ExecutorState s(m);
  double x[3] = {0, 0, 0};
  ASSERT_EQ(step(m, s, 0.0, x, 3), StepResult::ok);
  EXPECT_EQ(s.phase, 0);
  EXPECT_EQ(s.flows[0].node, 0);
  EXPECT_EQ(s.flows[1].node, 0);
  x[0] = 1;  // a goes X -> Y; b, whose classifier says stay, does not follow
  ASSERT_EQ(step(m, s, 0.1, x, 3), StepResult::ok);
  EXPECT_EQ(s.flows[0].node, 1);
  EXPECT_TRUE(s.flows[0].switched);
  EXPECT_EQ(s.flows[1].node, 0);
  EXPECT_FALSE(s.flows[1].switched);
  EXPECT_EQ(s.flows[1].status, FlowStatus::running);
  x[1] = 1;  // now b, on its own
  ASSERT_EQ(step(m, s, 0.2, x, 3), StepResult::ok);
  EXPECT_EQ(s.flows[1].node, 1);
  EXPECT_FALSE(s.flows[0].switched);
  x[2] = 1;  // the phase switches: a enters Z; b is in Q, phase 1's entry, already
  ASSERT_EQ(step(m, s, 0.3, x, 3), StepResult::ok);
  EXPECT_EQ(s.phase, 1);
  EXPECT_EQ(s.flows[0].node, 2);
  EXPECT_TRUE(s.flows[0].switched);
  EXPECT_EQ(s.flows[0].previous, 1);
  EXPECT_EQ(s.counts[0](1, 2), 1);
  EXPECT_FALSE(s.flows[1].switched);
  // A phase switch takes precedence over the flows' own choices: from X, a goes to Z directly.
  ExecutorState t(m);
  x[1] = x[2] = 0;
  x[0] = 0;
  step(m, t, 0.0, x, 3);
  x[0] = x[2] = 1;  // a would take X -> Y, but the phase switches on the same tick
  step(m, t, 0.1, x, 3);
  EXPECT_EQ(t.phase, 1);
  EXPECT_EQ(t.flows[0].node, 2);
  EXPECT_EQ(t.counts[0](0, 1), 0);
  EXPECT_EQ(t.flows[1].node, 1);
  EXPECT_TRUE(t.flows[1].switched);
}

// Flows start at their own start times; a flow starting after a phase switch starts in the entry
// MP of the phase active then. (The combination approach starts every flow at the earliest time.)
TEST(Executor, HierarchicalFlowsStartAtTheirOwnOffsets) {
  const SkillModel m = phase_model();
  ExecutorState s(m);
  reset(m, s, {0.0, 0.5});
  double x[3] = {0, 0, 0};
  step(m, s, 0.0, x, 3);
  EXPECT_EQ(s.flows[0].node, 0);
  EXPECT_EQ(s.flows[1].node, -1);
  EXPECT_EQ(s.flows[1].status, FlowStatus::not_started);
  x[1] = 1;  // b's classifier would switch, but b has not started
  step(m, s, 0.1, x, 3);
  EXPECT_EQ(s.flows[1].node, -1);
  step(m, s, 0.5, x, 3);  // b starts in P (and decides from the next tick on)
  EXPECT_EQ(s.flows[1].node, 0);
  EXPECT_TRUE(s.flows[1].switched);
  step(m, s, 0.6, x, 3);
  EXPECT_EQ(s.flows[1].node, 1);
  // b late beyond a phase switch: it starts in phase 1's entry, Q.
  reset(m, s, {0.0, 0.5});
  x[1] = 0;
  x[2] = 1;
  step(m, s, 0.0, x, 3);
  step(m, s, 0.1, x, 3);
  EXPECT_EQ(s.phase, 1);
  EXPECT_EQ(s.flows[0].node, 2);
  EXPECT_EQ(s.flows[1].node, -1);
  step(m, s, 0.5, x, 3);
  EXPECT_EQ(s.flows[1].node, 1);
  // Before any flow starts there is no phase.
  reset(m, s, {0.3, 0.5});
  step(m, s, 0.0, x, 3);
  EXPECT_EQ(s.phase, -1);
}

// The learned hierarchical box model: the higher level has the phases of the contacts, and a
// replay of a training demonstration runs every flow through its demonstrated MPs.
TEST(Executor, HierarchicalReplayOfTheBoxTask) {
  const DemoSet set = box_set(6);
  LearnerConfig config;
  config.approach = Approach::hierarchical;
  const SkillModel model = learn(set, config);
  ASSERT_TRUE(model.sync_groups.empty());
  ASSERT_GE(model.phases.size(), 2u);
  int trained = 0;
  for (const PhaseNode& p : model.phases)
    for (const PhaseFlow& f : p.flows)
      for (const PhaseMp& mp : f.mps) trained += is_trained(mp.classifier.kind) ? 1 : 0;
  EXPECT_GE(trained, 2);  // the flows decide within phases
  int reproduced = 0;
  for (const Demonstration& d : set.demos) {
    ExecutorState s(model);
    std::vector<std::vector<int>> seq(2);
    for (int i = 0; i < d.num_samples(); ++i) {
      ASSERT_EQ(step(model, s, d.t[i], d.F.col(i).data(), static_cast<int>(d.F.rows())), StepResult::ok);
      for (int c = 0; c < 2; ++c)
        if (s.flows[c].switched) seq[c].push_back(s.flows[c].node);
    }
    reproduced += seq[0] == label_sequence(d, 0) && seq[1] == label_sequence(d, 1) ? 1 : 0;
  }
  EXPECT_GE(reproduced, 5) << "of 6";
}

// The looped sawing task (2-5 synchronous Push/Pull strokes, release at each hand's pace): the
// replay of every training demonstration runs its number of strokes and enters every stroke MP
// in both flows on the same sample, over several seeds.
TEST(Executor, ReplayOfSawingRunsEveryStrokeInBothFlowsTogether) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    KinematicTeacherConfig tc;
    tc.task = KinematicTask::sawing;
    tc.demonstrations = 10;
    tc.seed = seed;
    const DemoSet set = teach_kinematic(tc);
    const SkillModel model = learn(set, LearnerConfig{});
    ASSERT_EQ(model.sync_groups.size(), 3u) << seed;  // entries into the first Push, Push -> Pull, Pull -> Push
    for (const Demonstration& d : set.demos) {
      ExecutorState s(model);
      std::vector<std::vector<int>> seq(2);
      std::vector<std::vector<std::pair<int, int>>> strokes(2);  // (sample, MP) of each Push / Pull entry
      for (int i = 0; i < d.num_samples(); ++i) {
        ASSERT_EQ(step(model, s, d.t[i], d.F.col(i).data(), static_cast<int>(d.F.rows())), StepResult::ok);
        for (int c = 0; c < 2; ++c) {
          if (!s.flows[c].switched) continue;
          seq[c].push_back(s.flows[c].node);
          const std::string& mp = model.flows[c].nodes[s.flows[c].node].mp;
          if (mp == "Push" || mp == "Pull") strokes[c].emplace_back(i, s.flows[c].node);
        }
      }
      for (int c = 0; c < 2; ++c)
        EXPECT_EQ(seq[c], label_sequence(d, c)) << "seed " << seed << " " << d.name << " flow " << c;
      EXPECT_EQ(strokes[0], strokes[1]) << "seed " << seed << " " << d.name;
    }
  }
}

TEST(Executor, StepAllocatesNothing) {
#if !SEQSYNC_COUNT_MALLOC
  GTEST_SKIP() << "malloc is interposed by the sanitizer";
#else
  const DemoSet set = box_set(6);
  for (Approach approach : {Approach::sync, Approach::hierarchical, Approach::combination})
    for (ClassifierType type : {ClassifierType::svm, ClassifierType::sparse_lr, ClassifierType::progress}) {
      LearnerConfig config;
      config.classifier.type = type;
      config.approach = approach;
      const SkillModel model = learn(set, config);
      ExecutorState s(model);
      const std::vector<double> starts = {0.0, 0.5};
      reset(model, s, starts);
      // Sanity check of the counter itself.
      seqsync::test::g_allocations = 0;
      seqsync::test::g_counting = true;
      void* volatile probe = std::malloc(16);
      seqsync::test::g_counting = false;
      std::free(probe);
      ASSERT_EQ(seqsync::test::g_allocations.load(), 1);

      const Demonstration& d = set.demos[0];
      long switches = 0;
      seqsync::test::g_allocations = 0;
      seqsync::test::g_counting = true;
      for (int i = 0; i < d.num_samples(); ++i) {
        step(model, s, d.t[i], d.F.col(i).data(), static_cast<int>(d.F.rows()));
        for (const auto& f : s.flows) switches += f.switched ? 1 : 0;
      }
      reset(model, s, starts);
      seqsync::test::g_counting = false;
      EXPECT_EQ(seqsync::test::g_allocations.load(), 0) << to_string(type) << " " << to_string(approach);
      EXPECT_GE(switches, 9);  // the run did go through the task
    }
  // Order constraints: the wait and the bookkeeping allocate nothing either.
  const SkillModel ordered = ordered_model();
  ExecutorState s(ordered);
  double x[2] = {0, 1};
  seqsync::test::g_allocations = 0;
  seqsync::test::g_counting = true;
  for (int i = 0; i < 10; ++i) {
    x[0] = i >= 5 ? 1 : 0;
    step(ordered, s, 0.1 * i, x, 2);
  }
  seqsync::test::g_counting = false;
  EXPECT_EQ(seqsync::test::g_allocations.load(), 0);
  EXPECT_EQ(s.flows[1].node, 1);
#endif
}

// The soak test (issue 15): 10,000 steps per second, paced, for SEQSYNC_SOAK_SECONDS of wall time
// (60 by default, 10 under the sanitizers), with random finite, NaN, infinite and out-of-range
// inputs and now and then a time that does not increase or a reset. No step allocates (where
// malloc can be counted), memory stays flat, and every step returns one of the documented results.
TEST(Executor, SoakTenThousandStepsPerSecond) {
#ifdef SEQSYNC_SANITIZED
  double seconds = 10.0;
#else
  double seconds = 60.0;
#endif
  if (const char* env = std::getenv("SEQSYNC_SOAK_SECONDS"); env != nullptr && *env != '\0') seconds = std::atof(env);
  const DemoSet set = box_set(6);
  const SkillModel model = learn(set, LearnerConfig{});
  ExecutorState state(model);
  const std::vector<double> starts = {0.0, 0.5};  // made once: a braced list per reset would allocate
  reset(model, state, starts);
  const int d = static_cast<int>(model.task.features.size());
  std::vector<double> x(static_cast<size_t>(d));
  std::uint64_t rng = 0x9e3779b97f4a7c15ULL;
  const auto next = [&rng]() {  // xorshift64*: no allocation, reproducible
    rng ^= rng >> 12, rng ^= rng << 25, rng ^= rng >> 27;
    return rng * 2685821657736338717ULL;
  };
  const auto uniform = [&]() { return static_cast<double>(next() >> 11) / 9007199254740992.0; };
  const auto rss_kib = []() {
    std::ifstream statm("/proc/self/statm");
    long pages = 0, resident = 0;
    statm >> pages >> resident;
    return resident * (::sysconf(_SC_PAGESIZE) / 1024);
  };
  const Demonstration& demo = set.demos[0];
  long counts[4] = {0, 0, 0, 0};
  double t = 0.0;
  long step_index = 0, rss_start = 0, unknown_status = 0;
#if SEQSYNC_COUNT_MALLOC
  seqsync::test::g_allocations = 0;
#endif
  const auto start = std::chrono::steady_clock::now();
  for (int second = 0; second < static_cast<int>(std::ceil(seconds)); ++second) {
    if (second == 1) rss_start = rss_kib();  // after the first second: every buffer touched
#if SEQSYNC_COUNT_MALLOC
    seqsync::test::g_counting = second >= 1;
#endif
    for (int k = 0; k < 10000; ++k, ++step_index) {
      const int column = static_cast<int>(step_index % demo.num_samples());
      for (int i = 0; i < d; ++i) x[static_cast<size_t>(i)] = demo.F(i, column) + 0.01 * (uniform() - 0.5);
      const double u = uniform();
      const int i = static_cast<int>(next() % static_cast<std::uint64_t>(d));
      if (u < 0.05)
        x[static_cast<size_t>(i)] = std::nan("");
      else if (u < 0.08)
        x[static_cast<size_t>(i)] = (next() & 1) != 0 ? INFINITY : -INFINITY;
      else if (u < 0.15)
        x[static_cast<size_t>(i)] = (uniform() - 0.5) * 2e6;  // far out of any range
      double when = t + 0.02;
      if (u > 0.99) when = t;  // time not increasing
      if (column == 0 && u > 0.5) {
        reset(model, state, starts);
        t = 0.0, when = 0.02;
      }
      const StepResult r = step(model, state, when, x.data(), d);
      ++counts[static_cast<int>(r)];
      if (r != StepResult::time_not_increasing) t = when;
      for (const FlowState& f : state.flows) unknown_status += f.status > FlowStatus::stalled ? 1 : 0;
    }
    // Paced: the next 10,000 steps start when this second of wall time is over.
    std::this_thread::sleep_until(start + std::chrono::seconds(second + 1));
  }
#if SEQSYNC_COUNT_MALLOC
  seqsync::test::g_counting = false;
  EXPECT_EQ(seqsync::test::g_allocations.load(), 0);
#endif
  const long growth = rss_kib() - rss_start;
  EXPECT_LT(growth, 1024) << "KiB of resident memory gained over " << seconds << " s";
  EXPECT_EQ(counts[static_cast<int>(StepResult::wrong_size)], 0);
  EXPECT_EQ(unknown_status, 0);
  EXPECT_GT(counts[static_cast<int>(StepResult::ok)], 0);
  EXPECT_GT(counts[static_cast<int>(StepResult::input_rejected)], 0);
  EXPECT_GT(counts[static_cast<int>(StepResult::time_not_increasing)], 0);
  EXPECT_EQ(step_index, 10000L * static_cast<long>(std::ceil(seconds)));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), std::ceil(seconds) + 5.0)
      << "fewer than 10,000 steps per second";
}

}  // namespace
}  // namespace seqsync
