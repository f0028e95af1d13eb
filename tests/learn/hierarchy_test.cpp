#include "seqsync/learn/hierarchy.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "../test_util.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync {
namespace {

// Two flows a, b at 50 Hz (phases shorter than 5 samples merge), with a contact feature each:
// labels as in test::labelled_set, contacts as strings of '0' and '1', one character per sample.
DemoSet contact_set(const std::vector<std::vector<std::string>>& labels,
                    const std::vector<std::vector<std::string>>& contacts) {
  DemoSet set = test::labelled_set({"a", "b"}, labels, 0.02);
  set.task.features = {"a.x", "b.x", "a.contact", "b.contact"};
  set.task.flows[0].contacts = {2};
  set.task.flows[1].contacts = {3};
  for (size_t m = 0; m < set.demos.size(); ++m) {
    Demonstration& d = set.demos[m];
    d.F.conservativeResize(4, d.F.cols());
    for (int c = 0; c < 2; ++c)
      for (int i = 0; i < d.num_samples(); ++i)
        d.F(2 + c, i) = contacts[m][c][static_cast<size_t>(i)] == '1' ? 1.0 : 0.0;
  }
  return set;
}

std::string repeat(char c, int n) { return std::string(static_cast<size_t>(n), c); }

// Three demonstrations of 30 samples: a grasps (a.contact) and releases, b touches nothing.
//   demo 0: a.contact 1 on [10, 20) and a one-sample flicker at 4; a X|Y|Z at 10, 20; b P|Q at 15
//   demo 1: a.contact 1 on [0, 2) (too short: joins the next) and [8, 22) but a dropout at 15;
//           a X|Y|Z at 10, 24; b P|Q at 25
//   demo 2: as demo 0 without the flicker
DemoSet grasp_set() {
  const std::string d0 = repeat('0', 4) + "1" + repeat('0', 5) + repeat('1', 10) + repeat('0', 10);
  const std::string d1 = "11" + repeat('0', 6) + repeat('1', 7) + "0" + repeat('1', 6) + repeat('0', 8);
  const std::string d2 = repeat('0', 10) + repeat('1', 10) + repeat('0', 10);
  const std::string none = repeat('0', 30);
  const std::string a0 = repeat('X', 10) + repeat('Y', 10) + repeat('Z', 10);
  const std::string a1 = repeat('X', 10) + repeat('Y', 14) + repeat('Z', 6);
  const std::string b0 = repeat('P', 15) + repeat('Q', 15);
  const std::string b1 = repeat('P', 25) + repeat('Q', 5);
  return contact_set({{a0, b0}, {a1, b1}, {a0, b0}}, {{d0, none}, {d1, none}, {d2, none}});
}

TEST(CombinationGraph, NodesAreCombinationsAndEdgesTheirChanges) {
  // a: X X Y Y Y; b: P P P Q Q  ->  (X,P) (Y,P) (Y,Q); second demo switches both at once:
  // a: X X Y Y, b: P P Q Q  ->  (X,P) (Y,Q).
  const DemoSet set = test::labelled_set({"a", "b"}, {{"XXYYY", "PPPQQ"}, {"XXYY", "PPQQ"}});
  const CombinationGraph g = build_combination_graph(set);
  ASSERT_EQ(g.combinations.size(), 3u);
  EXPECT_EQ(g.combinations[0], (std::vector<int>{0, 0}));
  EXPECT_EQ(g.combinations[1], (std::vector<int>{1, 0}));
  EXPECT_EQ(g.combinations[2], (std::vector<int>{1, 1}));
  EXPECT_EQ(g.initial_count, (std::vector<int>{2, 0, 0}));
  // (X,P) -> (Y,P) in demo 0 and (X,P) -> (Y,Q) directly in demo 1: both flows at once.
  EXPECT_EQ(g.successors[0], (std::vector<int>{1, 2}));
  EXPECT_EQ(g.successors[1], (std::vector<int>{2}));
  EXPECT_TRUE(g.successors[2].empty());
  // Training data of (X,P): demo 0 stay [0,2), switch to 1 [2,3); demo 1 stay [0,2), switch to 2 [2,4).
  const NodeTrainingData& d = g.training[0];
  ASSERT_EQ(d.ranges.size(), 4u);
  EXPECT_EQ(d.classes, (std::vector<int>{kStay, 1, kStay, 2}));
  EXPECT_EQ(d.ranges[1].begin, 2);
  EXPECT_EQ(d.ranges[1].end, 3);
  EXPECT_EQ(d.ranges[3].demo, 1);
  EXPECT_EQ(d.ranges[3].end, 4);
  // The last combination only stays.
  EXPECT_EQ(g.training[2].classes, (std::vector<int>{kStay, kStay}));
}

TEST(PhaseGraph, ContactStretchesMergeShortOnes) {
  const DemoSet set = grasp_set();
  const std::vector<int> contacts = contact_features(set.task);
  EXPECT_EQ(contacts, (std::vector<int>{2, 3}));
  // Worked by hand: the flicker at 4 joins [0, 4); the dropout at 15 joins [8, 15); the short
  // first stretch [0, 2) of demo 1 joins the one after it.
  struct Expected {
    std::vector<int> contacts;
    int begin, end;
  };
  const std::vector<std::vector<Expected>> expected = {{{{0, 0}, 0, 10}, {{1, 0}, 10, 20}, {{0, 0}, 20, 30}},
                                                       {{{0, 0}, 0, 8}, {{1, 0}, 8, 22}, {{0, 0}, 22, 30}},
                                                       {{{0, 0}, 0, 10}, {{1, 0}, 10, 20}, {{0, 0}, 20, 30}}};
  for (size_t m = 0; m < 3; ++m) {
    const auto stretches = contact_stretches(set.demos[m], contacts, 5);
    ASSERT_EQ(stretches.size(), expected[m].size()) << m;
    for (size_t k = 0; k < stretches.size(); ++k) {
      EXPECT_EQ(stretches[k].contacts, expected[m][k].contacts) << m << " " << k;
      EXPECT_EQ(stretches[k].begin, expected[m][k].begin) << m << " " << k;
      EXPECT_EQ(stretches[k].end, expected[m][k].end) << m << " " << k;
    }
  }
  // Without merging every flicker is a stretch: demo 0 has five.
  EXPECT_EQ(contact_stretches(set.demos[0], contacts, 1).size(), 5u);
}

TEST(PhaseGraph, PhasesEntryMpsAndTheHigherLevelGraph) {
  const DemoSet set = grasp_set();
  const PhaseGraph g = build_phase_graph(set);
  // Approach (0, 0), grasp (1, 0), release (0, 0) again: a second visit, another phase.
  ASSERT_EQ(g.phases.size(), 3u);
  EXPECT_EQ(g.phases[0].contacts, (std::vector<int>{0, 0}));
  EXPECT_EQ(g.phases[1].contacts, (std::vector<int>{1, 0}));
  EXPECT_EQ(g.phases[2].contacts, (std::vector<int>{0, 0}));
  EXPECT_EQ(g.phases[0].visit, 0);
  EXPECT_EQ(g.phases[2].visit, 1);
  EXPECT_EQ(g.initial_count, (std::vector<int>{3, 0, 0}));
  EXPECT_EQ(g.successors, (std::vector<std::vector<int>>{{1}, {2}, {}}));
  // MP ids: a X=0 Y=1 Z=2; b P=0 Q=1. Entries: phase 1 begins with a in Y in demos 0 and 2, in X
  // in demo 1 (the grasp came early); phase 2 with a in Z, Y, Z and b in Q, P, Q.
  EXPECT_EQ(g.phases[0].entry, (std::vector<int>{0, 0}));
  EXPECT_EQ(g.phases[1].entry, (std::vector<int>{1, 0}));
  EXPECT_EQ(g.phases[2].entry, (std::vector<int>{2, 1}));
  EXPECT_EQ(g.phases[0].mps, (std::vector<std::vector<int>>{{0}, {0}}));
  EXPECT_EQ(g.phases[1].mps, (std::vector<std::vector<int>>{{0, 1}, {0, 1}}));
  EXPECT_EQ(g.phases[2].mps, (std::vector<std::vector<int>>{{1, 2}, {0, 1}}));
  // The higher-level classifier of phase 1: its stretch stays, the release stretch switches.
  const NodeTrainingData& d = g.training[1];
  EXPECT_EQ(d.classes, (std::vector<int>{kStay, 1, kStay, 1, kStay, 1}));
  EXPECT_EQ(d.ranges[2].begin, 8);
  EXPECT_EQ(d.ranges[2].end, 22);
  EXPECT_EQ(d.ranges[3].begin, 22);
  EXPECT_EQ(d.ranges[3].end, 30);
  // A tie of entries goes to the lowest MP id: with demo 2 gone, phase 1 has X once and Y once.
  DemoSet two = set;
  two.demos.pop_back();
  EXPECT_EQ(build_phase_graph(two).phases[1].entry[0], 0);
}

// The lower level of a phase: a flow node's data cut to the phase, worked by hand.
TEST(PhaseGraph, PhaseNodeDataIsCutToThePhase) {
  const DemoSet set = grasp_set();
  const PhaseGraph g = build_phase_graph(set);
  const auto graphs = build_sequence_graphs(set);
  const auto cut = [&](int flow, int mp, int phase) {
    return phase_node_data(node_training_data(graphs[flow], mp, graphs, nullptr), graphs[flow].nodes[mp],
                           g.phases[phase]);
  };
  // b's P in the grasp phase: demos 0 and 2 stay [10, 15) and switch to Q [15, 20); demo 1 stays
  // all of [8, 22) (its switch at 25 is in the release phase).
  const PhaseNodeData p1 = cut(1, 0, 1);
  EXPECT_EQ(p1.successors, (std::vector<int>{1}));
  ASSERT_EQ(p1.training.ranges.size(), 5u);
  EXPECT_EQ(p1.training.classes, (std::vector<int>{kStay, 1, kStay, kStay, 1}));
  EXPECT_EQ(p1.training.ranges[0].begin, 10);
  EXPECT_EQ(p1.training.ranges[0].end, 15);
  EXPECT_EQ(p1.training.ranges[1].begin, 15);
  EXPECT_EQ(p1.training.ranges[1].end, 20);
  EXPECT_EQ(p1.training.ranges[2].demo, 1);
  EXPECT_EQ(p1.training.ranges[2].begin, 8);
  EXPECT_EQ(p1.training.ranges[2].end, 22);
  // a's Y in the release phase: demo 1 stays [22, 24) and switches [24, 30); demos 0 and 2 enter
  // Z as the phase begins (switch ranges [20, 30)).
  const PhaseNodeData y2 = cut(0, 1, 2);
  EXPECT_EQ(y2.successors, (std::vector<int>{2}));
  EXPECT_EQ(y2.training.classes, (std::vector<int>{1, kStay, 1, 1}));
  EXPECT_EQ(y2.training.ranges[1].begin, 22);
  EXPECT_EQ(y2.training.ranges[1].end, 24);
  // b's P in the approach phase leaves it only in the next phase: it stays, terminal in the phase.
  const PhaseNodeData p0 = cut(1, 0, 0);
  EXPECT_TRUE(p0.successors.empty());
  EXPECT_EQ(p0.training.classes, (std::vector<int>{kStay, kStay, kStay}));
}

// A task without contact features has one phase: the concurrent sequence graphs of all MPs.
TEST(PhaseGraph, WithoutContactsOnePhase) {
  const DemoSet set = test::labelled_set({"a", "b"}, {{"XXYYY", "PPPQQ"}, {"XXXYY", "PQQQQ"}});
  const PhaseGraph g = build_phase_graph(set);
  ASSERT_EQ(g.phases.size(), 1u);
  EXPECT_TRUE(g.phases[0].contacts.empty());
  EXPECT_EQ(g.initial_count, (std::vector<int>{2}));
  EXPECT_TRUE(g.successors[0].empty());
  EXPECT_EQ(g.phases[0].mps, (std::vector<std::vector<int>>{{0, 1}, {0, 1}}));
  EXPECT_EQ(g.phases[0].entry, (std::vector<int>{0, 0}));
  // Every flow node keeps its whole implicit data and successors.
  const auto graphs = build_sequence_graphs(set);
  const NodeTrainingData whole = node_training_data(graphs[0], 0, graphs, nullptr);
  const PhaseNodeData cut = phase_node_data(whole, graphs[0].nodes[0], g.phases[0]);
  EXPECT_EQ(cut.successors, graphs[0].nodes[0].successors);
  EXPECT_EQ(cut.training.classes, whole.classes);
}

// The kinematic box task: checked against the labels and contacts directly. Every phase's
// stretches tile their demonstration; the hold phase (both hands on the box) contains both flows'
// Lift -> MoveLeft, so the phase's lower level, not the higher one, orders those transitions:
// the thesis's failure (the WAM moves left, the SCHUNK does not follow) can happen there.
TEST(PhaseGraph, BoxHoldPhaseContainsBothLiftToMoveLeft) {
  KinematicTeacherConfig tc;
  tc.demonstrations = 5;
  tc.rate_hz = 50;
  const DemoSet set = teach_kinematic(tc);
  const PhaseGraph g = build_phase_graph(set);
  const std::vector<int> contacts = contact_features(set.task);
  for (int m = 0; m < static_cast<int>(set.demos.size()); ++m) {
    std::vector<SampleRange> mine;
    for (const Phase& p : g.phases)
      for (const SampleRange& s : p.stretches)
        if (s.demo == m) mine.push_back(s);
    std::sort(mine.begin(), mine.end(), [](const SampleRange& x, const SampleRange& y) { return x.begin < y.begin; });
    ASSERT_FALSE(mine.empty());
    EXPECT_EQ(mine.front().begin, 0);
    EXPECT_EQ(mine.back().end, set.demos[m].num_samples());
    for (size_t k = 1; k < mine.size(); ++k) EXPECT_EQ(mine[k].begin, mine[k - 1].end);
  }
  int hold = -1;
  for (size_t p = 0; p < g.phases.size(); ++p)
    if (g.phases[p].contacts == std::vector<int>{1, 1}) hold = static_cast<int>(p);
  ASSERT_GE(hold, 0);
  const auto graphs = build_sequence_graphs(set);
  for (int c = 0; c < 2; ++c) {
    const auto& names = set.mp_names[static_cast<size_t>(c)];
    const int lift = static_cast<int>(std::find(names.begin(), names.end(), "Lift") - names.begin());
    const int left = static_cast<int>(std::find(names.begin(), names.end(), "MoveLeft") - names.begin());
    ASSERT_LT(left, static_cast<int>(names.size()));
    const PhaseNodeData d =
        phase_node_data(node_training_data(graphs[c], lift, graphs, nullptr), graphs[c].nodes[lift], g.phases[hold]);
    EXPECT_EQ(d.successors, (std::vector<int>{left})) << c;
    // Independently: in every demonstration the sample where flow c enters MoveLeft has both contacts.
    for (const Demonstration& demo : set.demos) {
      int at = -1;
      for (int i = 1; i < demo.num_samples() && at < 0; ++i)
        if (demo.labels[c][i] == left && demo.labels[c][i - 1] == lift) at = i;
      ASSERT_GE(at, 0);
      for (int f : contacts) EXPECT_GT(demo.F(f, at), 0.5) << demo.name;
    }
  }
}

}  // namespace
}  // namespace seqsync
