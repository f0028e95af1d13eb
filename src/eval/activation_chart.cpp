#include "seqsync/eval/activation_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace seqsync::eval {

namespace {

std::string escape(const std::string& s) { return xml_escape(s); }

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", v);
  return buf;
}

// A colour-blind-friendly palette (Okabe-Ito), then greys.
const char* colour(int k) {
  static const char* palette[] = {"#0072B2", "#E69F00", "#009E73", "#CC79A7",
                                  "#56B4E9", "#D55E00", "#F0E442", "#999999"};
  return palette[k % 8];
}

}  // namespace

std::map<std::string, std::string> mp_colours(const std::vector<ActivationRow>& rows) {
  std::map<std::string, int> order;
  for (const auto& row : rows)
    for (const auto& mp : row.mps)
      if (!order.count(mp)) order.emplace(mp, static_cast<int>(order.size()));
  std::map<std::string, std::string> colours;
  for (const auto& [mp, k] : order) colours.emplace(mp, colour(k));
  return colours;
}

std::string activation_svg(const std::vector<double>& t, const std::vector<ActivationRow>& rows,
                           const std::string& title) {
  const double left = 90, right = 20, top = title.empty() ? 10 : 34, row_h = 34, axis_h = 40, legend_h = 28;
  const double width = 760;
  const double plot_w = width - left - right;
  const double height = top + row_h * rows.size() + axis_h + legend_h;
  const double t0 = t.empty() ? 0.0 : t.front();
  const double t1 = t.empty() ? 1.0 : std::max(t.back(), t0 + 1e-9);
  auto x_of = [&](double time) { return left + plot_w * (time - t0) / (t1 - t0); };

  const std::map<std::string, std::string> colours = mp_colours(rows);

  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fmt(width) + "\" height=\"" + fmt(height) +
                    "\" viewBox=\"0 0 " + fmt(width) + " " + fmt(height) +
                    "\" font-family=\"sans-serif\" font-size=\"12\" class=\"activation-chart\">\n";
  if (!title.empty())
    svg += "<text x=\"" + fmt(left) + "\" y=\"20\" font-weight=\"bold\">" + escape(title) + "</text>\n";
  for (size_t r = 0; r < rows.size(); ++r) {
    const ActivationRow& row = rows[r];
    const double y = top + row_h * r;
    svg += "<text x=\"" + fmt(left - 8) + "\" y=\"" + fmt(y + row_h / 2 + 4) + "\" text-anchor=\"end\">" +
           escape(row.flow) + "</text>\n";
    size_t i = 0;
    while (i < row.nodes.size()) {
      size_t j = i;
      while (j < row.nodes.size() && row.nodes[j] == row.nodes[i]) ++j;
      const int node = row.nodes[i];
      if (node >= 0 && node < static_cast<int>(row.mps.size())) {
        const double xa = x_of(t[i]);
        const double xb = j < t.size() ? x_of(t[j]) : x_of(t1);
        const std::string& mp = row.mps[node];
        svg += "<rect x=\"" + fmt(xa) + "\" y=\"" + fmt(y + 4) + "\" width=\"" + fmt(std::max(0.5, xb - xa)) +
               "\" height=\"" + fmt(row_h - 8) + "\" fill=\"" + colours.at(mp) + "\"><title>" + escape(row.flow) +
               ": " + escape(mp) + " from " + fmt(t[i]) + " s</title></rect>\n";
        if (xb - xa > 7.0 * static_cast<double>(mp.size()))
          svg += "<text x=\"" + fmt(xa + 4) + "\" y=\"" + fmt(y + row_h / 2 + 4) + "\" fill=\"white\">" + escape(mp) +
                 "</text>\n";
      }
      i = j;
    }
  }
  // Time axis.
  const double ay = top + row_h * rows.size() + 6;
  svg += "<line x1=\"" + fmt(left) + "\" y1=\"" + fmt(ay) + "\" x2=\"" + fmt(left + plot_w) + "\" y2=\"" + fmt(ay) +
         "\" stroke=\"black\"/>\n";
  const double span = t1 - t0;
  const double step = span > 60 ? 10 : span > 20 ? 5 : span > 8 ? 2 : 1;
  for (double s = std::ceil(t0 / step) * step; s <= t1 + 1e-9; s += step) {
    svg += "<line x1=\"" + fmt(x_of(s)) + "\" y1=\"" + fmt(ay) + "\" x2=\"" + fmt(x_of(s)) + "\" y2=\"" + fmt(ay + 5) +
           "\" stroke=\"black\"/><text x=\"" + fmt(x_of(s)) + "\" y=\"" + fmt(ay + 18) + "\" text-anchor=\"middle\">" +
           fmt(s) + "</text>\n";
  }
  svg +=
      "<text x=\"" + fmt(left + plot_w / 2) + "\" y=\"" + fmt(ay + 32) + "\" text-anchor=\"middle\">time in s</text>\n";
  // Legend.
  double lx = left;
  const double ly = ay + 40;
  for (const auto& [mp, fill] : colours) {
    svg += "<rect x=\"" + fmt(lx) + "\" y=\"" + fmt(ly) + "\" width=\"12\" height=\"12\" fill=\"" + fill + "\"/>";
    svg += "<text x=\"" + fmt(lx + 16) + "\" y=\"" + fmt(ly + 11) + "\">" + escape(mp) + "</text>\n";
    lx += 30 + 7.0 * static_cast<double>(mp.size());
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace seqsync::eval
