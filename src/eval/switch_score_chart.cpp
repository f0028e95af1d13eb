#include "seqsync/eval/switch_score_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "seqsync/eval/activation_chart.hpp"

namespace seqsync::eval {

std::string switch_score_svg(const std::vector<double>& t, const std::vector<ScoreRow>& rows, const std::string& title,
                             double t_end) {
  // The activation chart's geometry (activation_chart.cpp), so the two line up one above the other.
  const double left = 90, right = 20, top = title.empty() ? 10 : 34, row_h = 70, axis_h = 40;
  const double width = 760, plot_w = width - left - right;
  const double height = top + row_h * rows.size() + axis_h;
  const double t0 = t.empty() ? 0.0 : t.front();
  double t1 = t.empty() ? 1.0 : std::max(t.back(), t0 + 1e-9);
  if (t_end > t1) t1 = t_end;
  auto x_of = [&](double time) { return left + plot_w * (time - t0) / (t1 - t0); };
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + svg_number(width) + "\" height=\"" +
                    svg_number(height) + "\" viewBox=\"0 0 " + svg_number(width) + " " + svg_number(height) +
                    "\" font-family=\"sans-serif\" font-size=\"12\" class=\"switch-score-chart\" data-t0=\"" +
                    number_text(t0) + "\" data-t1=\"" + number_text(t1) + "\">\n";
  if (!title.empty())
    svg += "<text x=\"" + svg_number(left) + "\" y=\"20\" font-weight=\"bold\">" + xml_escape(title) + "</text>\n";
  for (size_t r = 0; r < rows.size(); ++r) {
    const ScoreRow& row = rows[r];
    const double y0 = top + row_h * r + 6, h = row_h - 14;
    auto y_of = [&](double s) { return y0 + h * (1.0 - std::clamp(s, 0.0, 1.0)); };
    svg += "<text x=\"" + svg_number(left - 8) + "\" y=\"" + svg_number(y0 + h / 2 + 4) + "\" text-anchor=\"end\">" +
           xml_escape(row.flow) + "</text>\n";
    svg += "<rect x=\"" + svg_number(left) + "\" y=\"" + svg_number(y0) + "\" width=\"" + svg_number(plot_w) +
           "\" height=\"" + svg_number(h) + "\" fill=\"#fafafa\" stroke=\"#bbb\"/>\n";
    svg += "<line x1=\"" + svg_number(left) + "\" y1=\"" + svg_number(y_of(0.5)) + "\" x2=\"" +
           svg_number(left + plot_w) + "\" y2=\"" + svg_number(y_of(0.5)) +
           "\" stroke=\"#999\" stroke-dasharray=\"4,3\"/>\n";
    for (const char* label : {"1", "0.5", "0"})
      svg += "<text x=\"" + svg_number(left + 3) + "\" y=\"" +
             svg_number(y_of(std::atof(label)) + (label[0] == '1' ? 10 : -2)) + "\" font-size=\"9\" fill=\"#777\">" +
             label + "</text>\n";
    for (double s : row.switch_times)
      svg += "<line class=\"switch\" data-time=\"" + number_text(s) + "\" x1=\"" + svg_number(x_of(s)) + "\" y1=\"" +
             svg_number(y0) + "\" x2=\"" + svg_number(x_of(s)) + "\" y2=\"" + svg_number(y0 + h) +
             "\" stroke=\"#D55E00\"/>\n";
    // The scores as polylines broken at NaN, at most one point per horizontal pixel step.
    std::string points;
    auto flush = [&]() {
      if (!points.empty())
        svg += "<polyline class=\"switch-score\" data-flow=\"" + xml_escape(row.flow) +
               "\" fill=\"none\" stroke=\"#0072B2\" stroke-width=\"1.2\" points=\"" + points + "\"/>\n";
      points.clear();
    };
    double last_x = -1e9;
    for (size_t i = 0; i < row.score.size() && i < t.size(); ++i) {
      if (std::isnan(row.score[i])) {
        flush();
        last_x = -1e9;
        continue;
      }
      const double x = x_of(t[i]);
      const bool last = i + 1 == row.score.size() || std::isnan(row.score[i + 1]);
      if (x - last_x < 0.5 && !last) continue;
      points += svg_number(x) + "," + svg_number(y_of(row.score[i])) + " ";
      last_x = x;
    }
    flush();
  }
  const double ay = top + row_h * rows.size() + 2;
  svg += "<line x1=\"" + svg_number(left) + "\" y1=\"" + svg_number(ay) + "\" x2=\"" + svg_number(left + plot_w) +
         "\" y2=\"" + svg_number(ay) + "\" stroke=\"black\"/>\n";
  const double span = t1 - t0;
  const double step = span > 60 ? 10 : span > 20 ? 5 : span > 8 ? 2 : 1;
  for (double s = std::ceil(t0 / step) * step; s <= t1 + 1e-9; s += step)
    svg += "<text x=\"" + svg_number(x_of(s)) + "\" y=\"" + svg_number(ay + 14) + "\" text-anchor=\"middle\">" +
           svg_number(s) + "</text>\n";
  svg += "<text x=\"" + svg_number(left + plot_w / 2) + "\" y=\"" + svg_number(ay + 30) +
         "\" text-anchor=\"middle\">time in s (orange: the flow's switches; dashed: the decision boundary)</text>\n";
  svg += "</svg>\n";
  return svg;
}

}  // namespace seqsync::eval
