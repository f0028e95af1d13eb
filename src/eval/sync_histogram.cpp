#include "seqsync/eval/sync_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "seqsync/eval/activation_chart.hpp"

namespace seqsync::eval {

std::string sync_histogram_svg(const TransitionPair& pair, const std::vector<SequenceGraph>& graphs,
                               const SyncConfig& config) {
  std::vector<double> diffs;
  for (const MatchedSwitch& m : pair.occurrences) diffs.push_back(m.a - m.b);
  const double thr = config.mean_threshold > 0 ? config.mean_threshold : 0.5;
  const double band = std::sqrt(std::max(0.0, config.var_threshold));
  // The axis: symmetric about 0, covering the data, the threshold lines and the band.
  double r = std::max(1.5 * thr, std::abs(pair.mean) + band);
  for (double d : diffs) r = std::max(r, std::abs(d) * 1.05);
  const double bin = thr / 8;
  const int bins = static_cast<int>(std::ceil(2 * r / bin));
  r = bins * bin / 2;
  std::vector<int> counts(static_cast<size_t>(bins), 0);
  for (double d : diffs) counts[static_cast<size_t>(std::clamp(static_cast<int>((d + r) / bin), 0, bins - 1))]++;
  const int top_count = std::max(1, *std::max_element(counts.begin(), counts.end()));

  const double width = 340, height = 190, left = 30, right = 10, top = 36, plot_h = 100;
  const double plot_w = width - left - right;
  auto x_of = [&](double v) { return left + plot_w * (v + r) / (2 * r); };
  const double base = top + plot_h;
  const std::string name_a = graphs[pair.a.flow].describe(pair.a), name_b = graphs[pair.b.flow].describe(pair.b);
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + svg_number(width) + "\" height=\"" +
                    svg_number(height) + "\" viewBox=\"0 0 " + svg_number(width) + " " + svg_number(height) +
                    "\" font-family=\"sans-serif\" font-size=\"11\" class=\"sync-histogram\" data-sp=\"" +
                    (pair.sync ? "1" : "0") + "\">\n<title>" + xml_escape(name_a) + " minus " + xml_escape(name_b) +
                    "</title>\n";
  svg += "<text x=\"4\" y=\"13\" font-weight=\"bold\">" + xml_escape(name_a) + "</text>\n";
  svg += "<text x=\"4\" y=\"27\">minus " + xml_escape(name_b) + (pair.sync ? "  (SP)" : "") + "</text>\n";
  // The variance threshold's band about the observed mean, the |mean| threshold's lines, the mean.
  const double b0 = std::max(-r, pair.mean - band), b1 = std::min(r, pair.mean + band);
  svg += "<rect class=\"variance-band\" x=\"" + svg_number(x_of(b0)) + "\" y=\"" + svg_number(top) + "\" width=\"" +
         svg_number(std::max(0.0, x_of(b1) - x_of(b0))) + "\" height=\"" + svg_number(plot_h) +
         "\" fill=\"#9be09b\" opacity=\"0.35\"/>\n";
  for (double t : {-thr, thr})
    svg += "<line class=\"mean-threshold\" data-value=\"" + svg_number(t * 1000) + "\" x1=\"" + svg_number(x_of(t)) +
           "\" y1=\"" + svg_number(top) + "\" x2=\"" + svg_number(x_of(t)) + "\" y2=\"" + svg_number(base) +
           "\" stroke=\"#D55E00\" stroke-width=\"1.5\" stroke-dasharray=\"4,2\"/>\n";
  for (int k = 0; k < bins; ++k) {
    if (counts[static_cast<size_t>(k)] == 0) continue;
    const double h = plot_h * counts[static_cast<size_t>(k)] / top_count;
    char lo[32];
    std::snprintf(lo, sizeof(lo), "%.3f", -r + k * bin);
    svg += "<rect class=\"bar\" data-count=\"" + std::to_string(counts[static_cast<size_t>(k)]) + "\" x=\"" +
           svg_number(x_of(-r + k * bin) + 0.5) + "\" y=\"" + svg_number(base - h) + "\" width=\"" +
           svg_number(std::max(0.5, plot_w * bin / (2 * r) - 1)) + "\" height=\"" + svg_number(h) +
           "\" fill=\"#0072B2\"><title>" + std::to_string(counts[static_cast<size_t>(k)]) + " from " + lo +
           " s</title></rect>\n";
  }
  svg += "<line class=\"mean\" x1=\"" + svg_number(x_of(pair.mean)) + "\" y1=\"" + svg_number(top) + "\" x2=\"" +
         svg_number(x_of(pair.mean)) + "\" y2=\"" + svg_number(base) + "\" stroke=\"black\"/>\n";
  svg += "<line x1=\"" + svg_number(left) + "\" y1=\"" + svg_number(base) + "\" x2=\"" + svg_number(left + plot_w) +
         "\" y2=\"" + svg_number(base) + "\" stroke=\"black\"/>\n";
  char text[200];
  for (double t : {-r, 0.0, r}) {
    std::snprintf(text, sizeof(text), "%.2f", t);
    svg += "<text x=\"" + svg_number(x_of(t)) + "\" y=\"" + svg_number(base + 13) + "\" text-anchor=\"middle\">" +
           text + "</text>\n";
  }
  std::snprintf(text, sizeof(text), "start-time difference in s; %d matched pairs", static_cast<int>(diffs.size()));
  svg += "<text x=\"" + svg_number(left) + "\" y=\"" + svg_number(base + 27) + "\">" + text + "</text>\n";
  std::snprintf(text, sizeof(text), "mean %.3f s (|mean| &lt; %.3g), variance %.4f s&#178; (&lt; %.3g)%s", pair.mean,
                thr, pair.variance, config.var_threshold, pair.pooled ? ", pooled entries decide" : "");
  svg += "<text x=\"" + svg_number(left) + "\" y=\"" + svg_number(base + 41) + "\">" + text + "</text>\n";
  svg += "</svg>\n";
  return svg;
}

std::vector<const TransitionPair*> histogram_pairs(const SyncAnalysis& analysis, int others) {
  std::vector<const TransitionPair*> sps, rest;
  for (const TransitionPair& p : analysis.pairs) {
    if (p.sync)
      sps.push_back(&p);
    else if (!p.a.is_start() && !p.b.is_start())  // flow starts are never SPs: no near miss
      rest.push_back(&p);
  }
  std::stable_sort(rest.begin(), rest.end(), [](const TransitionPair* a, const TransitionPair* b) {
    return std::abs(a->mean) < std::abs(b->mean);
  });
  if (static_cast<int>(rest.size()) > others) rest.resize(static_cast<size_t>(std::max(0, others)));
  // Back into analysis order.
  std::sort(rest.begin(), rest.end());
  sps.insert(sps.end(), rest.begin(), rest.end());
  return sps;
}

}  // namespace seqsync::eval
