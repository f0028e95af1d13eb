#include "seqsync/eval/sync_histogram.hpp"

#include <gtest/gtest.h>

#include <regex>

namespace seqsync::eval {
namespace {

std::vector<SequenceGraph> two_flows() {
  std::vector<SequenceGraph> g(2);
  g[0].flow = 0;
  g[0].flow_name = "left";
  g[0].mp_names = {"Init", "Up"};
  g[1].flow = 1;
  g[1].flow_name = "right";
  g[1].mp_names = {"Init", "Up"};
  return g;
}

TransitionPair pair_with(const std::vector<double>& diffs, bool sync) {
  TransitionPair p;
  p.a = {0, 0, 1};
  p.b = {1, 0, 1};
  double sum = 0;
  for (size_t m = 0; m < diffs.size(); ++m) {
    p.occurrences.push_back({static_cast<int>(m), 2.0 + diffs[m], 2.0, 0, 0});
    sum += diffs[m];
  }
  p.mean = sum / diffs.size();
  p.sync = sync;
  return p;
}

double number(const std::string& s, const std::string& name, size_t from) {
  const size_t a = s.find(" " + name + "=\"", from) + name.size() + 3;
  return std::stod(s.substr(a, s.find('"', a) - a));
}

TEST(SyncHistogram, OneCountPerDemonstrationAndTheThresholdsDrawn) {
  const std::vector<double> diffs = {0.02, -0.03, 0.05, 0.01, 0.30, -0.02};
  const TransitionPair p = pair_with(diffs, true);
  SyncConfig config;  // |mean| < 0.5 s, variance < 0.3 s^2
  const std::string svg = sync_histogram_svg(p, two_flows(), config);
  EXPECT_NE(svg.find("class=\"sync-histogram\" data-sp=\"1\""), std::string::npos);
  int total = 0, bars = 0;
  const std::regex bar("class=\"bar\" data-count=\"([0-9]+)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), bar); it != std::sregex_iterator(); ++it) {
    total += std::stoi((*it)[1]);
    ++bars;
  }
  EXPECT_EQ(total, static_cast<int>(diffs.size()));
  EXPECT_GE(bars, 2);  // 0.30 is bins away from the others
  // The |mean| threshold's two lines, symmetric about the zero of the axis.
  const size_t lo = svg.find("class=\"mean-threshold\"");
  const size_t hi = svg.find("class=\"mean-threshold\"", lo + 1);
  ASSERT_NE(hi, std::string::npos);
  const double x_lo = number(svg, "x1", lo), x_hi = number(svg, "x1", hi);
  // The plot spans [left 30, 330]: zero in the middle at 180.
  EXPECT_NEAR((x_lo + x_hi) / 2, 180.0, 0.11);
  // The variance band: mean -+ sqrt(0.3) s, on the same scale as the lines (+-0.5 s).
  const size_t band = svg.find("class=\"variance-band\"");
  ASSERT_NE(band, std::string::npos);
  const double px_per_s = (x_hi - x_lo) / (2 * config.mean_threshold);
  EXPECT_NEAR(number(svg, "width", band), 2 * std::sqrt(config.var_threshold) * px_per_s, 0.3);
  EXPECT_NE(svg.find("left: Init -&gt; Up"), std::string::npos);
  EXPECT_EQ(sync_histogram_svg(pair_with(diffs, false), two_flows(), config).find("data-sp=\"1\""), std::string::npos);
}

TEST(SyncHistogram, PairsDrawnAreTheSpsThenTheNearestMisses) {
  SyncAnalysis a;
  a.pairs = {pair_with({1.0, 1.2}, false), pair_with({0.0, 0.1}, true), pair_with({-0.7, -0.6}, false),
             pair_with({2.0, 2.5}, false)};
  a.pairs.push_back(pair_with({0.0, 0.0}, false));
  a.pairs.back().a = {0, kNoMp, 0};  // a flow start: never an SP, no near miss
  const std::vector<const TransitionPair*> drawn = histogram_pairs(a, 2);
  ASSERT_EQ(drawn.size(), 3u);
  EXPECT_EQ(drawn[0], &a.pairs[1]);
  EXPECT_EQ(drawn[1], &a.pairs[0]);  // |mean| 1.1, in analysis order before
  EXPECT_EQ(drawn[2], &a.pairs[2]);  // |mean| 0.65
}

}  // namespace
}  // namespace seqsync::eval
