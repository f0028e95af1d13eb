#include "seqsync/eval/trajectory_chart.hpp"

#include <gtest/gtest.h>

#include <map>
#include <regex>

namespace seqsync::eval {
namespace {

// A hand (flow "left", moving in x and z) and an object ("box", moving in y), two demonstrations
// of 40 samples: left runs Init, then Reach from sample 15 (demo 0) or 20 (demo 1), then Lift in
// demo 1 from sample 30.
DemoSet small_set() {
  DemoSet set;
  set.task.name = "t";
  set.task.rate_hz = 10;
  set.task.features = {"left.x", "left.y", "left.z", "box.x", "box.y", "box.z"};
  set.task.flows = {{"left", {0, 1, 2}, {}}};
  set.mp_names = {{"Init", "Reach", "Lift"}};
  for (int m = 0; m < 2; ++m) {
    Demonstration d;
    d.name = "demo_" + std::to_string(m) + ".csv";
    const int n = 40;
    d.t.resize(n);
    d.F.setZero(6, n);
    d.labels.assign(1, std::vector<int>(n, 0));
    for (int i = 0; i < n; ++i) {
      d.t[i] = 0.1 * i;
      d.F(0, i) = 0.01 * i;         // left.x
      d.F(1, i) = 0.001 * (i % 2);  // left.y: jitter
      d.F(2, i) = 0.005 * i + m * 0.01;
      d.F(4, i) = 0.002 * i;  // box.y
      d.labels[0][i] = i < (m == 0 ? 15 : 20) ? 0 : (m == 1 && i >= 30 ? 2 : 1);
    }
    set.demos.push_back(d);
  }
  return set;
}

TEST(TrajectoryChart, SegmentsColouredByTheirFlowsMp) {
  const DemoSet set = small_set();
  const std::string svg = trajectory_svg(set, "trajectories");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  // One panel per position: the hand first, then the object.
  const std::regex panel("class=\"trajectory-panel\" data-position=\"([^\"]+)\"");
  std::vector<std::string> panels;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), panel); it != std::sregex_iterator(); ++it)
    panels.push_back((*it)[1]);
  EXPECT_EQ(panels, (std::vector<std::string>{"left", "box"}));
  // The legend's colour of every MP, and every segment drawn in its MP's colour.
  std::map<std::string, std::string> legend;
  const std::regex entry("class=\"legend-entry\" data-mp=\"([^\"]+)\"><rect [^>]*fill=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), entry); it != std::sregex_iterator(); ++it)
    legend[(*it)[1]] = (*it)[2];
  ASSERT_EQ(legend.size(), 3u);
  EXPECT_NE(legend["Init"], legend["Reach"]);
  EXPECT_NE(legend["Reach"], legend["Lift"]);
  std::map<std::string, int> segments;
  const std::regex segment("class=\"mp-segment\" data-mp=\"([^\"]+)\" data-flow=\"left\"[^>]*stroke=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), segment); it != std::sregex_iterator(); ++it) {
    EXPECT_EQ((*it)[2], legend[(*it)[1]]) << (*it)[1];
    ++segments[(*it)[1]];
  }
  // Label runs per demonstration (2 and 3), in both panels (the box takes left's MPs).
  EXPECT_EQ(segments["Init"], 2 * 2);
  EXPECT_EQ(segments["Reach"], 2 * 2);
  EXPECT_EQ(segments["Lift"], 1 * 2);
  // The hand's plane: x and z, the object's the two that move most (y first by spread).
  EXPECT_NE(svg.find("x 0.00 to 0.39 m"), std::string::npos) << svg.substr(0, 2000);
  EXPECT_NE(svg.find(">z "), std::string::npos);
  EXPECT_NE(svg.find("box (colours: left's MP)"), std::string::npos);
}

TEST(TrajectoryChart, AtMostMaxPointsPerDemonstrationKeepingMpChanges) {
  const DemoSet set = small_set();
  const std::string svg = trajectory_svg(set, "", 8);
  // Demo 0's Init segment of the hand: samples 0..15 every 5th (stride 40/8), its last (14) and
  // the next run's first (15): 0, 5, 10, 14, 15.
  const size_t first = svg.find("class=\"mp-segment\" data-mp=\"Init\"");
  ASSERT_NE(first, std::string::npos);
  const size_t p = svg.find("points=\"", first) + 8;
  const std::string points = svg.substr(p, svg.find('"', p) - p);
  EXPECT_EQ(std::count(points.begin(), points.end(), ','), 5) << points;
}

}  // namespace
}  // namespace seqsync::eval
