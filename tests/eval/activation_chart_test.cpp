#include "seqsync/eval/activation_chart.hpp"

#include <gtest/gtest.h>

namespace seqsync::eval {
namespace {

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(ActivationChart, OneBarPerActivationWithSharedColours) {
  const std::vector<double> t = {0, 1, 2, 3, 4, 5};
  const std::vector<ActivationRow> rows = {{"wam", {"Init", "Lift"}, {0, 0, 0, 1, 1, 1}},
                                           {"schunk", {"Init", "Lift"}, {-1, 0, 0, 1, 1, 1}}};
  const std::string svg = activation_svg(t, rows, "sync <test>");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("sync &lt;test&gt;"), std::string::npos);  // escaped
  // 4 bars + 2 legend swatches.
  EXPECT_EQ(count(svg, "<rect"), 6);
  // Lift has one colour in both rows: its bars' fill appears 2 + 1 (legend) times.
  const size_t lift = svg.find("schunk: Lift");
  ASSERT_NE(lift, std::string::npos);
  const size_t fill = svg.rfind("fill=\"", lift);
  const std::string colour = svg.substr(fill, 14);  // fill="#RRGGBB"
  EXPECT_EQ(count(svg, colour), 3);
  // The schunk bar starts at t = 1: x = 90 + 650 * 1/5 = 220.
  EXPECT_NE(svg.find("x=\"220.0\""), std::string::npos);
}

// The attribute `name` of the first element after `from`, or "".
std::string attribute(const std::string& s, const std::string& name, size_t from = 0) {
  const size_t a = s.find(" " + name + "=\"", from);
  if (a == std::string::npos) return "";
  const size_t b = a + name.size() + 3;
  return s.substr(b, s.find('"', b) - b);
}

// Charts of one scene share the longest run's axis: a shorter run's bars get the longer one's scale.
TEST(ActivationChart, SharedAxisEndGivesEveryChartOneScale) {
  const std::vector<ActivationRow> rows = {{"wam", {"Init", "Lift"}, {0, 1, 1, 1, 1, 1}}};
  ActivationOptions shared;
  shared.t_end = 10.0;
  const std::string short_run = activation_svg({0, 1, 2, 3, 4, 5}, rows, "", shared);
  EXPECT_EQ(attribute(short_run, "data-t0"), "0");
  EXPECT_EQ(attribute(short_run, "data-t1"), "10");
  // Lift from t = 1: x = 90 + 650 * 1/10 = 155, to the run's end at 5 s: width 650 * 4/10 = 260.
  const size_t lift = short_run.find("wam: Lift");
  ASSERT_NE(lift, std::string::npos);
  const size_t rect = short_run.rfind("<rect", lift);
  EXPECT_EQ(attribute(short_run, "x", rect), "155.0");
  EXPECT_EQ(attribute(short_run, "width", rect), "260.0");
  // An end before the last tick does not cut the run.
  shared.t_end = 2.0;
  EXPECT_EQ(attribute(activation_svg({0, 1, 2, 3, 4, 5}, rows, "", shared), "data-t1"), "5");
}

TEST(ActivationChart, SyncEventsMarkedOnTheirRows) {
  const std::vector<double> t = {0, 1, 2, 3, 4, 5};
  const std::vector<ActivationRow> rows = {{"wam", {"Init", "Lift"}, {0, 0, 0, 1, 1, 1}},
                                           {"schunk", {"Init", "Lift"}, {0, 0, 0, 0, 1, 1}}};
  ActivationOptions options;
  options.events = {{0, 3.0, 0, false, "wam: Init -> Lift"}, {1, 4.0, 0, false, "schunk: Init -> Lift"}};
  const std::string svg = activation_svg(t, rows, "", options);
  EXPECT_EQ(count(svg, "class=\"sync-event\""), 2);
  const size_t first = svg.find("class=\"sync-event\"");
  EXPECT_EQ(attribute(svg, "data-time", first), "3");
  EXPECT_EQ(attribute(svg, "data-row", first), "0");
  // At x = 90 + 650 * 3/5 = 480, within row 0 (top 10, 34 high); dashed: not joint.
  const size_t line = svg.find("<line", first);
  EXPECT_EQ(attribute(svg, "x1", line), "480.0");
  EXPECT_EQ(attribute(svg, "y1", line), "11.0");
  EXPECT_EQ(attribute(svg, "y2", line), "43.0");
  EXPECT_NE(svg.substr(line, svg.find("/>", line) - line).find("stroke-dasharray"), std::string::npos);
  const size_t second = svg.find("class=\"sync-event\"", first + 1);
  EXPECT_EQ(attribute(svg, "x1", svg.find("<line", second)), "610.0");
  EXPECT_EQ(attribute(svg, "y1", svg.find("<line", second)), "45.0");
  EXPECT_NE(svg.find("SP1"), std::string::npos);
  EXPECT_NE(svg.find("SPk: a switch along a member of sync group k"), std::string::npos);  // the legend
  // Joint events are solid; without events, neither markers nor their legend.
  options.events[0].joint = true;
  const std::string joint = activation_svg(t, rows, "", options);
  const size_t jl = joint.find("<line", joint.find("class=\"sync-event\""));
  EXPECT_EQ(joint.substr(jl, joint.find("/>", jl) - jl).find("stroke-dasharray"), std::string::npos);
  EXPECT_EQ(activation_svg(t, rows).find("sync-event"), std::string::npos);
  EXPECT_EQ(activation_svg(t, rows).find("SPk"), std::string::npos);
}

}  // namespace
}  // namespace seqsync::eval
