#include "seqsync/learn/hierarchy.hpp"

#include <gtest/gtest.h>

#include "../test_util.hpp"

namespace seqsync {
namespace {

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

}  // namespace
}  // namespace seqsync
