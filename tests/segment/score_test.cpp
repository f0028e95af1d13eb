// Segmentation scores on tiny label strings worked by hand.
#include "seqsync/segment/score.hpp"

#include <gtest/gtest.h>

#include "../test_util.hpp"
#include "seqsync/data/error.hpp"

namespace seqsync {
namespace {

// dt = 0.1 s: sample i is at i / 10 s.
TEST(Score, HandWorkedExample) {
  // Reference: A until 1.0 s, B until 2.0 s, then C. Found (names differ): x until 1.1 s, y until
  // 1.5 s, z after: the extra boundary at 1.5 s matches nothing, the one at 2.0 s is missed.
  const DemoSet ref = test::labelled_set({"f"}, {{"AAAAAAAAAABBBBBBBBBBCCCCC"}});
  const DemoSet found = test::labelled_set({"f"}, {{"xxxxxxxxxxxyyyyzzzzzzzzzz"}});
  ScoreConfig config;
  config.tolerance = 0.15;
  const SegmentationScore s = score_segmentation(found, ref, config);
  ASSERT_EQ(s.flows.size(), 1u);
  const FlowScore& f = s.flows[0];
  // Matching by shared samples: x-A (10), y-B (4), z-C (5) = 19 of 25.
  EXPECT_EQ(matched_name(ref, f, 0), "A");
  EXPECT_EQ(matched_name(ref, f, 1), "B");
  EXPECT_EQ(matched_name(ref, f, 2), "C");
  EXPECT_NEAR(f.accuracy, 19.0 / 25.0, 1e-12);
  // Reference transitions at 1.0 and 2.0 s; nearest found at 1.1 and 1.5 s.
  EXPECT_EQ(f.timing.count, 2);
  EXPECT_NEAR(f.timing.mean, 0.3, 1e-9);
  EXPECT_NEAR(f.timing.median, 0.3, 1e-9);
  EXPECT_NEAR(f.timing.max, 0.5, 1e-9);
  EXPECT_EQ(f.found_boundaries, 2);
  EXPECT_EQ(f.reference_boundaries, 2);
  EXPECT_EQ(f.matched_boundaries, 1);
  EXPECT_DOUBLE_EQ(f.precision, 0.5);
  EXPECT_DOUBLE_EQ(f.recall, 0.5);
  EXPECT_DOUBLE_EQ(f.f1, 0.5);
}

TEST(Score, BoundariesMatchOneToOneNearestFirst) {
  // Reference boundaries at 1.0 and 1.3 s, found ones at 1.1 and 1.5 s, tolerance 0.25 s: the
  // nearest pair (1.0, 1.1) goes first, so 1.3 pairs with 1.5, not with the used 1.1.
  const DemoSet ref = test::labelled_set({"f"}, {{"AAAAAAAAAABBBCCCCCC"}});
  const DemoSet found = test::labelled_set({"f"}, {{"AAAAAAAAAAABBBBCCCC"}});
  ScoreConfig config;
  config.tolerance = 0.25;
  const FlowScore f = score_segmentation(found, ref, config).flows[0];
  EXPECT_EQ(f.matched_boundaries, 2);
  EXPECT_DOUBLE_EQ(f.f1, 1.0);
  // One found boundary cannot serve two reference boundaries.
  const DemoSet one = test::labelled_set({"f"}, {{"AAAAAAAAAAABBBBBBBB"}});
  const FlowScore g = score_segmentation(one, ref, config).flows[0];
  EXPECT_EQ(g.matched_boundaries, 1);
  EXPECT_DOUBLE_EQ(g.recall, 0.5);
  EXPECT_DOUBLE_EQ(g.precision, 1.0);
}

TEST(Score, PerfectAndEmpty) {
  const DemoSet ref = test::labelled_set({"a", "b"}, {{"AAABBB", "PPPPQQ"}, {"AABBBB", "PQQQQQ"}});
  const SegmentationScore s = score_segmentation(ref, ref, ScoreConfig{});
  for (const auto& f : s.flows) {
    EXPECT_DOUBLE_EQ(f.accuracy, 1.0);
    EXPECT_DOUBLE_EQ(f.timing.max, 0.0);
    EXPECT_DOUBLE_EQ(f.f1, 1.0);
  }
  // No found transitions at all: the timing error is the demonstration's duration.
  const DemoSet flat = test::labelled_set({"a", "b"}, {{"xxxxxx", "yyyyyy"}, {"xxxxxx", "yyyyyy"}});
  const FlowScore f = score_segmentation(flat, ref, ScoreConfig{}).flows[0];
  EXPECT_NEAR(f.timing.max, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(f.recall, 0.0);
  EXPECT_DOUBLE_EQ(f.f1, 0.0);
}

TEST(Score, RestJoinsTheMpBeforeIt) {
  // A human segmentation with rests (R) between movements, and one at the very start.
  const DemoSet ref = test::labelled_set({"f"}, {{"RRAAARRBBBRR"}});
  const DemoSet merged = merge_rest(ref, "R");
  std::string labels;
  for (int id : merged.demos[0].labels[0]) labels += merged.mp_names[0][id];
  EXPECT_EQ(labels, "AAAAAAABBBBB");
  // Scored with rest_label, the boundaries into rest are gone: only the onset of B is left.
  const DemoSet found = test::labelled_set({"f"}, {{"xxxxxxxyyyyy"}});
  ScoreConfig config;
  config.tolerance = 0.05;
  EXPECT_EQ(score_segmentation(found, ref, config).flows[0].reference_boundaries, 4);
  config.rest_label = "R";
  const FlowScore f = score_segmentation(found, ref, config).flows[0];
  EXPECT_EQ(f.reference_boundaries, 1);
  EXPECT_DOUBLE_EQ(f.f1, 1.0);
  EXPECT_DOUBLE_EQ(f.accuracy, 1.0);
}

TEST(Score, MismatchedSetsAreRefused) {
  const DemoSet ref = test::labelled_set({"a"}, {{"AAABBB"}, {"AABBBB"}});
  DemoSet other = test::labelled_set({"a"}, {{"AAABBB"}, {"AABBBB"}});
  other.demos[1].name = "elsewhere.csv";
  EXPECT_THROW(score_segmentation(other, ref, ScoreConfig{}, "out", "ref"), InputError);
  const DemoSet shorter = test::labelled_set({"a"}, {{"AAABB"}, {"AABBB"}});
  EXPECT_THROW(score_segmentation(shorter, ref, ScoreConfig{}), InputError);
  const DemoSet fewer = test::labelled_set({"a"}, {{"AAABBB"}});
  EXPECT_THROW(score_segmentation(fewer, ref, ScoreConfig{}), InputError);
  const DemoSet renamed_flow = test::labelled_set({"z"}, {{"AAABBB"}, {"AABBBB"}});
  EXPECT_THROW(score_segmentation(renamed_flow, ref, ScoreConfig{}), InputError);
  ScoreConfig bad;
  bad.tolerance = -1.0;
  EXPECT_NE(check(bad), "");
}

// The Segmenter's MPs take the names of the teacher's MPs they match (the scene's outcome rules
// name MPs), goals with them; an MP that matches nothing keeps its name.
TEST(NamedAfter, FoundMpsTakeTheNamesOfTheReferenceMpsTheyMatch) {
  const DemoSet truth = test::labelled_set({"a"}, {{"XXXXYYYY"}, {"XXXYYYYY"}});
  DemoSet found = test::labelled_set({"a"}, {{"PPPPQQQR"}, {"PPPQQQQQ"}});
  GoalSet goals;
  goals.flows["a"]["Q"] = MpGoal{"world", Eigen::VectorXd::Constant(1, 0.5)};
  found.goals = goals;
  const DemoSet named = named_after(found, truth, score_segmentation(found, truth, ScoreConfig{}));
  EXPECT_EQ(named.mp_names[0], (std::vector<std::string>{"X", "Y", "R"}));
  ASSERT_TRUE(named.goals.has_value());
  ASSERT_EQ(named.goals->flows.at("a").count("Y"), 1u);
  EXPECT_EQ(named.goals->flows.at("a").at("Y").goal[0], 0.5);
  EXPECT_EQ(named.goals->flows.at("a").count("Q"), 0u);
  EXPECT_EQ(named.demos[0].labels, found.demos[0].labels);  // ids unchanged, only their names
}

}  // namespace
}  // namespace seqsync
