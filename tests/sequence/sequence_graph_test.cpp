#include "seqsync/sequence/sequence_graph.hpp"

#include <gtest/gtest.h>

#include "../test_util.hpp"
#include "seqsync/data/error.hpp"

namespace seqsync {
namespace {

TEST(SequenceGraph, NodesEdgesAndOccurrences) {
  // Flow a: X X Y Y X X Y (X->Y twice, Y->X once); flow b: P P P Q Q Q Q.
  const DemoSet set = test::labelled_set({"a", "b"}, {{"XXYYXXY", "PPPQQQQ"}, {"XYYYYYY", "PQQQQQQ"}}, 0.5);
  const auto graphs = build_sequence_graphs(set);
  ASSERT_EQ(graphs.size(), 2u);
  const SequenceGraph& a = graphs[0];
  const int X = 0, Y = 1;
  ASSERT_EQ(a.mp_names, (std::vector<std::string>{"X", "Y"}));
  EXPECT_EQ(a.nodes[X].initial_count, 2);
  EXPECT_EQ(a.nodes[Y].initial_count, 0);
  EXPECT_EQ(a.nodes[X].successors, std::vector<int>{Y});
  EXPECT_EQ(a.nodes[Y].successors, std::vector<int>{X});
  // Segments of X: demo 0 [0,2) and [4,6); demo 1 [0,1).
  ASSERT_EQ(a.nodes[X].segments.size(), 3u);
  EXPECT_EQ(a.nodes[X].segments[1].begin, 4);
  EXPECT_EQ(a.nodes[X].segments[1].end, 6);

  // Transitions are edges: start->X (2 demos), X->Y (3 occurrences: twice in demo 0, a loop),
  // Y->X (demo 0).
  ASSERT_EQ(a.transitions.size(), 3u);
  const Transition* start = a.find({0, kNoMp, X});
  const Transition* xy = a.find({0, X, Y});
  const Transition* yx = a.find({0, Y, X});
  ASSERT_TRUE(start && xy && yx);
  EXPECT_EQ(start->occurrences.size(), 2u);
  EXPECT_EQ(xy->occurrences.size(), 3u);
  EXPECT_EQ(yx->occurrences.size(), 1u);
  EXPECT_EQ(xy->demonstrations, 2);
  EXPECT_EQ(xy->max_per_demo, 2);
  EXPECT_TRUE(xy->repeats());
  EXPECT_FALSE(yx->repeats());
  EXPECT_EQ(yx->demonstrations, 1);
  // Times are the t of the first sample with the new label; in_demo gives them in time order.
  ASSERT_EQ(xy->in_demo(0).size(), 2u);
  EXPECT_DOUBLE_EQ(xy->in_demo(0)[0].time, 1.0);
  EXPECT_DOUBLE_EQ(xy->in_demo(0)[1].time, 3.0);
  EXPECT_DOUBLE_EQ(xy->in_demo(1)[0].time, 0.5);
  EXPECT_DOUBLE_EQ(yx->in_demo(0)[0].time, 2.0);
  EXPECT_TRUE(yx->in_demo(1).empty());
  EXPECT_DOUBLE_EQ(start->in_demo(1)[0].time, 0.0);
  // Data before and after each occurrence.
  EXPECT_EQ(xy->in_demo(0)[1].before.begin, 4);
  EXPECT_EQ(xy->in_demo(0)[1].before.end, 6);
  EXPECT_EQ(xy->in_demo(0)[1].after.begin, 6);
  EXPECT_EQ(xy->in_demo(0)[1].after.end, 7);
  EXPECT_EQ(start->in_demo(0)[0].before.size(), 0);
  EXPECT_EQ(start->in_demo(0)[0].after.end, 2);
  // Ordered by mean time over the occurrences: start (0), X->Y ((1 + 3 + 0.5) / 3 = 1.5), Y->X (2).
  EXPECT_EQ(a.transitions[0].id, (TransitionId{0, kNoMp, X}));
  EXPECT_EQ(a.transitions[1].id, (TransitionId{0, X, Y}));
  EXPECT_DOUBLE_EQ(a.transitions[1].mean_time(), 1.5);
  EXPECT_EQ(a.transitions[2].id, (TransitionId{0, Y, X}));
  EXPECT_EQ(a.describe(a.transitions[1].id), "a: X -> Y");
  EXPECT_EQ(a.describe(a.transitions[0].id), "a: start -> X");
}

TEST(SequenceGraph, EveryFlowStartsAtTheFirstSample) {
  const DemoSet set = test::labelled_set({"a", "b"}, {{"XXYY", "PQQQ"}, {"XXXY", "PPQQ"}});
  for (const auto& g : build_sequence_graphs(set)) {
    const Transition& start = g.transitions.front();
    EXPECT_TRUE(start.id.is_start());
    for (const auto& o : start.occurrences) EXPECT_EQ(o.sample, 0);
  }
}

TEST(SequenceGraph, SegmentsCoverEverySampleOnce) {
  const DemoSet set = test::labelled_set({"a"}, {{"XXYYZZXXYZ"}, {"XYZXYZXYZZ"}});
  const auto graphs = build_sequence_graphs(set);
  std::vector<std::vector<int>> covered(2, std::vector<int>(10, 0));
  for (const auto& node : graphs[0].nodes)
    for (const auto& s : node.segments)
      for (int i = s.begin; i < s.end; ++i) covered[s.demo][i]++;
  for (const auto& demo : covered)
    for (int c : demo) EXPECT_EQ(c, 1);
}

TEST(SequenceGraph, UnlabelledSetIsRefused) {
  DemoSet set = test::labelled_set({"a"}, {{"XXYY"}});
  set.demos[0].labels.clear();
  EXPECT_THROW(build_sequence_graphs(set), InputError);
}

}  // namespace
}  // namespace seqsync
