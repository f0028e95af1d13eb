#include "seqsync/eval/trajectory_chart.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>

#include "seqsync/eval/activation_chart.hpp"

namespace seqsync::eval {

namespace {

// A position of the task: its x, y, z feature rows and the flow whose MPs colour it.
struct Position {
  std::string name;
  std::array<int, 3> rows{};
  int flow = 0;
  bool hand = false;
};

std::vector<Position> positions(const Task& task) {
  std::vector<Position> out;
  for (size_t f = 0; f < task.features.size(); ++f) {
    const std::string& x = task.features[f];
    if (x.size() < 3 || x.compare(x.size() - 2, 2, ".x") != 0) continue;
    const std::string name = x.substr(0, x.size() - 2);
    Position p;
    p.name = name;
    p.rows = {static_cast<int>(f), task.feature_index(name + ".y"), task.feature_index(name + ".z")};
    if (p.rows[1] < 0 || p.rows[2] < 0) continue;
    for (size_t c = 0; c < task.flows.size(); ++c)
      if (std::find(task.flows[c].controls.begin(), task.flows[c].controls.end(), p.rows[0]) !=
          task.flows[c].controls.end()) {
        p.flow = static_cast<int>(c);
        p.hand = true;
      }
    out.push_back(p);
  }
  std::stable_partition(out.begin(), out.end(), [](const Position& p) { return p.hand; });  // hands first
  return out;
}

}  // namespace

std::string trajectory_svg(const DemoSet& set, const std::string& title, int max_points) {
  const std::vector<Position> panels = positions(set.task);
  // Colours by MP name, in order of first appearance over the flows.
  std::map<std::string, int> colours;
  std::vector<std::string> legend;
  for (const auto& names : set.mp_names)
    for (const auto& mp : names)
      if (colours.emplace(mp, static_cast<int>(colours.size())).second) legend.push_back(mp);

  const double panel_w = 250, panel_h = 230, gap = 20, top = title.empty() ? 10 : 34, legend_h = 30;
  const double plot = 180;  // the square plot area of a panel
  const double width = std::max(400.0, panels.size() * (panel_w + gap) + gap);
  const double height = top + panel_h + legend_h;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + svg_number(width) + "\" height=\"" +
                    svg_number(height) + "\" viewBox=\"0 0 " + svg_number(width) + " " + svg_number(height) +
                    "\" font-family=\"sans-serif\" font-size=\"12\" class=\"trajectory-chart\">\n";
  if (!title.empty()) svg += "<text x=\"20\" y=\"20\" font-weight=\"bold\">" + xml_escape(title) + "</text>\n";
  static const char* axis_name[] = {"x", "y", "z"};
  for (size_t p = 0; p < panels.size(); ++p) {
    const Position& pos = panels[p];
    // The two coordinates that move most over the set, in x, y, z order.
    std::array<double, 3> lo, hi;
    lo.fill(INFINITY);
    hi.fill(-INFINITY);
    for (const Demonstration& d : set.demos)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], d.F.row(pos.rows[a]).minCoeff());
        hi[a] = std::max(hi[a], d.F.row(pos.rows[a]).maxCoeff());
      }
    std::array<int, 3> order = {0, 1, 2};
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return hi[a] - lo[a] > hi[b] - lo[b]; });
    const int ax = std::min(order[0], order[1]), ay = std::max(order[0], order[1]);
    const double span = std::max({hi[ax] - lo[ax], hi[ay] - lo[ay], 1e-6});
    const double scale = plot / span;  // equal scales: pixels per metre
    const double x0 = gap + p * (panel_w + gap) + 50, y0 = top + 20;
    const double cx = (lo[ax] + hi[ax]) / 2, cy = (lo[ay] + hi[ay]) / 2;
    auto px = [&](double v) { return x0 + plot / 2 + (v - cx) * scale; };
    auto py = [&](double v) { return y0 + plot / 2 - (v - cy) * scale; };
    const std::string colour_of = pos.hand ? "" : " (colours: " + set.task.flows[pos.flow].name + "'s MP)";
    svg += "<g class=\"trajectory-panel\" data-position=\"" + xml_escape(pos.name) + "\" data-flow=\"" +
           xml_escape(set.task.flows[pos.flow].name) + "\"><text x=\"" + svg_number(x0) + "\" y=\"" +
           svg_number(y0 - 6) + "\">" + xml_escape(pos.name) + xml_escape(colour_of) + "</text>\n";
    svg += "<rect x=\"" + svg_number(x0) + "\" y=\"" + svg_number(y0) + "\" width=\"" + svg_number(plot) +
           "\" height=\"" + svg_number(plot) + "\" fill=\"none\" stroke=\"#bbb\"/>\n";
    char extent[160];
    std::snprintf(extent, sizeof(extent), "%s %.2f to %.2f m", axis_name[ax], cx - span / 2, cx + span / 2);
    svg += "<text x=\"" + svg_number(x0 + plot / 2) + "\" y=\"" + svg_number(y0 + plot + 16) +
           "\" text-anchor=\"middle\">" + extent + "</text>\n";
    std::snprintf(extent, sizeof(extent), "%s %.2f to %.2f m", axis_name[ay], cy - span / 2, cy + span / 2);
    svg += "<text transform=\"translate(" + svg_number(x0 - 8) + "," + svg_number(y0 + plot / 2) +
           ") rotate(-90)\" text-anchor=\"middle\">" + extent + "</text>\n";
    for (const Demonstration& d : set.demos) {
      const int n = d.num_samples();
      if (n == 0 || d.labels.empty()) continue;
      const std::vector<int>& label = d.labels[static_cast<size_t>(pos.flow)];
      const int stride = std::max(1, (n + max_points - 1) / std::max(1, max_points));
      // A segment per run of one label: its samples every `stride`, its first and last, and the
      // next run's first (so the line is continuous).
      int begin = 0;
      while (begin < n) {
        int end = begin;
        while (end < n && label[end] == label[begin]) ++end;
        const std::string& mp = set.mp_names[static_cast<size_t>(pos.flow)][static_cast<size_t>(label[begin])];
        std::string points;
        for (int i = begin; i <= std::min(end, n - 1); ++i) {
          if (i != begin && i != end && i != end - 1 && (i - begin) % stride != 0) continue;
          points += svg_number(px(d.F(pos.rows[ax], i))) + "," + svg_number(py(d.F(pos.rows[ay], i))) + " ";
        }
        svg += "<polyline class=\"mp-segment\" data-mp=\"" + xml_escape(mp) + "\" data-flow=\"" +
               xml_escape(set.task.flows[pos.flow].name) + "\" fill=\"none\" stroke-width=\"1.5\" stroke=\"" +
               mp_colour(colours[mp]) + "\" points=\"" + points + "\"/>\n";
        begin = end;
      }
    }
    svg += "</g>\n";
  }
  double lx = 20;
  const double ly = top + panel_h + 6;
  for (const std::string& mp : legend) {
    svg += "<g class=\"legend-entry\" data-mp=\"" + xml_escape(mp) + "\"><rect x=\"" + svg_number(lx) + "\" y=\"" +
           svg_number(ly) + "\" width=\"12\" height=\"12\" fill=\"" + mp_colour(colours[mp]) + "\"/><text x=\"" +
           svg_number(lx + 16) + "\" y=\"" + svg_number(ly + 11) + "\">" + xml_escape(mp) + "</text></g>\n";
    lx += 30 + 7.0 * static_cast<double>(mp.size());
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace seqsync::eval
