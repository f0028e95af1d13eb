#include "seqsync/eval/ground_truth.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "seqsync/eval/evaluate.hpp"

namespace seqsync::eval {
namespace {

SkillModel chain_model(const std::vector<std::string>& names) {
  SkillModel m;
  ModelFlow f;
  f.name = "wam";
  for (const auto& n : names) {
    ModelNode node;
    node.mp = n;
    f.nodes.push_back(node);
  }
  m.flows.push_back(f);
  m.flows.push_back(f);
  m.flows[1].name = "schunk";
  return m;
}

TEST(GroundTruth, ScenesHaveTheThesisOrderAndSyncPoints) {
  const GroundTruth box = ground_truth(sim::load_scene("box")->spec());
  EXPECT_EQ(box.order[0], (std::vector<std::string>{"Init", "Push", "Lift", "MoveLeft", "LetGo"}));
  EXPECT_EQ(box.order[1], (std::vector<std::string>{"Init", "Lift", "MoveLeft", "LetGo"}));
  ASSERT_EQ(box.sync_points.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    const auto& [a, b] = box.sync_points[k];
    EXPECT_EQ(box.order[a.flow][a.from + 1], box.order[b.flow][b.from + 1]);
  }
  const GroundTruth simple = ground_truth(sim::load_scene("simple")->spec());
  ASSERT_EQ(simple.sync_points.size(), 1u);
  EXPECT_EQ(simple.order[0][simple.sync_points[0].first.from + 1], "AboveHead");
}

TEST(GroundTruth, NodesMapByNameOrByPath) {
  const GroundTruth box = ground_truth(sim::load_scene("box")->spec());
  // Named like the scene: by name, whatever the node order.
  SkillModel named = chain_model({"Lift", "Init", "Bogus"});
  EXPECT_EQ(map_to_truth(named, box)[0], (std::vector<int>{2, 0, -1}));
  // Generated names: along the most frequent path from the initial node.
  SkillModel generated = chain_model({"wam_mp0", "wam_mp1", "wam_mp2"});
  generated.flows[0].initial_node = 0;
  generated.flows[0].transitions = {{{0, 0, 2}, 5, 1.0}, {{0, 0, 1}, 2, 1.0}, {{0, 2, 1}, 5, 2.0}};
  EXPECT_EQ(map_to_truth(generated, box)[0], (std::vector<int>{0, 2, 1}));
}

TEST(Wilson, MatchesPublishedIntervals) {
  // 8/10: [0.490, 0.943]; 0/6: [0, 0.390]; 6/6: [0.610, 1] (Wilson 1927; e.g. Newcombe 1998, table I).
  auto [lo, hi] = wilson95(8, 10);
  EXPECT_NEAR(lo, 0.4902, 1e-4);
  EXPECT_NEAR(hi, 0.9433, 1e-4);
  std::tie(lo, hi) = wilson95(0, 6);
  EXPECT_NEAR(lo, 0.0, 1e-12);
  EXPECT_NEAR(hi, 0.3903, 1e-4);
  std::tie(lo, hi) = wilson95(6, 6);
  EXPECT_NEAR(lo, 0.6097, 1e-4);
  EXPECT_NEAR(hi, 1.0, 1e-12);
}

// Hand-worked: 3/4 against 1/4 (Fisher's tea tasting). With the margins fixed, the first row's
// successes x = 0..4 have probabilities 1, 16, 36, 16, 1 (/70); the tables no more probable than
// x = 3 are x = 0, 1, 3, 4: p = 34/70.
TEST(Fisher, TeaTastingByHand) {
  EXPECT_NEAR(fisher_exact_p(3, 4, 1, 4), 34.0 / 70.0, 1e-12);
  EXPECT_NEAR(fisher_exact_p(1, 4, 3, 4), 34.0 / 70.0, 1e-12);  // symmetric
  EXPECT_NEAR(fisher_exact_p(4, 4, 0, 4), 2.0 / 70.0, 1e-12);
  EXPECT_NEAR(fisher_exact_p(2, 4, 2, 4), 1.0, 1e-12);
}

// Against scipy.stats.fisher_exact (SciPy 1.10, two-sided), the evaluation's table sizes.
TEST(Fisher, MatchesScipy) {
  EXPECT_NEAR(fisher_exact_p(95, 100, 80, 100), 0.002197232551984906, 1e-12);
  EXPECT_NEAR(fisher_exact_p(96, 100, 83, 100), 0.0045906189921709, 1e-12);
  EXPECT_NEAR(fisher_exact_p(100, 100, 90, 100), 0.0015420521254357008, 1e-12);
  EXPECT_NEAR(fisher_exact_p(7, 10, 0, 10), 0.0030959752321981426, 1e-12);
  EXPECT_NEAR(fisher_exact_p(20, 20, 0, 20) / 1.4508889103849688e-11, 1.0, 1e-9);
  EXPECT_EQ(fisher_exact_p(50, 100, 50, 100), 1.0);
  EXPECT_TRUE(std::isnan(fisher_exact_p(5, 4, 0, 4)));
}

TEST(Fisher, VersusSyncComparesEveryOtherApproach) {
  EvalResult r;
  r.approaches["sync"].successes = 95;
  r.approaches["sync"].trials = 100;
  r.approaches["implicit"].successes = 80;
  r.approaches["implicit"].trials = 100;
  const std::map<std::string, double> p = versus_sync(r);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NEAR(p.at("implicit"), 0.002197232551984906, 1e-12);
  r.approaches.erase("sync");
  EXPECT_TRUE(versus_sync(r).empty());
}

}  // namespace
}  // namespace seqsync::eval
