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

}  // namespace
}  // namespace seqsync::eval
