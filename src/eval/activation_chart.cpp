#include "seqsync/eval/activation_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace seqsync::eval {

namespace {

std::string escape(const std::string& s) { return xml_escape(s); }

}  // namespace

std::string svg_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", v);
  return buf;
}

const char* mp_colour(int k) {
  static const char* palette[] = {"#0072B2", "#E69F00", "#009E73", "#CC79A7",
                                  "#56B4E9", "#D55E00", "#F0E442", "#999999"};
  return palette[k % 8];
}

std::map<std::string, std::string> mp_colours(const std::vector<ActivationRow>& rows) {
  std::map<std::string, int> order;
  for (const auto& row : rows)
    for (const auto& mp : row.mps)
      if (!order.count(mp)) order.emplace(mp, static_cast<int>(order.size()));
  std::map<std::string, std::string> colours;
  for (const auto& [mp, k] : order) colours.emplace(mp, mp_colour(k));
  return colours;
}

std::string activation_svg(const std::vector<double>& t, const std::vector<ActivationRow>& rows,
                           const std::string& title, const ActivationOptions& options) {
  const double left = 90, right = 20, top = title.empty() ? 10 : 34, row_h = 34, axis_h = 40, legend_h = 28;
  const double width = 760;
  const double plot_w = width - left - right;
  const double events_h = options.events.empty() ? 0 : 18;
  const double height = top + row_h * rows.size() + axis_h + legend_h + events_h;
  const double t0 = t.empty() ? 0.0 : t.front();
  double t1 = t.empty() ? 1.0 : std::max(t.back(), t0 + 1e-9);
  if (options.t_end > t1) t1 = options.t_end;
  auto x_of = [&](double time) { return left + plot_w * (time - t0) / (t1 - t0); };

  const std::map<std::string, std::string> colours = mp_colours(rows);

  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + svg_number(width) + "\" height=\"" +
                    svg_number(height) + "\" viewBox=\"0 0 " + svg_number(width) + " " + svg_number(height) +
                    "\" font-family=\"sans-serif\" font-size=\"12\" class=\"activation-chart\" data-t0=\"" +
                    number_text(t0) + "\" data-t1=\"" + number_text(t1) + "\">\n";
  if (!title.empty())
    svg += "<text x=\"" + svg_number(left) + "\" y=\"20\" font-weight=\"bold\">" + escape(title) + "</text>\n";
  for (size_t r = 0; r < rows.size(); ++r) {
    const ActivationRow& row = rows[r];
    const double y = top + row_h * r;
    svg += "<text x=\"" + svg_number(left - 8) + "\" y=\"" + svg_number(y + row_h / 2 + 4) + "\" text-anchor=\"end\">" +
           escape(row.flow) + "</text>\n";
    size_t i = 0;
    while (i < row.nodes.size()) {
      size_t j = i;
      while (j < row.nodes.size() && row.nodes[j] == row.nodes[i]) ++j;
      const int node = row.nodes[i];
      if (node >= 0 && node < static_cast<int>(row.mps.size())) {
        const double xa = x_of(t[i]);
        const double xb = j < t.size() ? x_of(t[j]) : x_of(t.back());  // the run ends at its last tick
        const std::string& mp = row.mps[node];
        svg += "<rect x=\"" + svg_number(xa) + "\" y=\"" + svg_number(y + 4) + "\" width=\"" +
               svg_number(std::max(0.5, xb - xa)) + "\" height=\"" + svg_number(row_h - 8) + "\" fill=\"" +
               colours.at(mp) + "\"><title>" + escape(row.flow) + ": " + escape(mp) + " from " + svg_number(t[i]) +
               " s</title></rect>\n";
        if (xb - xa > 7.0 * static_cast<double>(mp.size()))
          svg += "<text x=\"" + svg_number(xa + 4) + "\" y=\"" + svg_number(y + row_h / 2 + 4) + "\" fill=\"white\">" +
                 escape(mp) + "</text>\n";
      }
      i = j;
    }
  }
  // Sync events: a dashed line across the row at the switch (solid where the whole group switched
  // on that tick), with the group's number above.
  for (const SyncMarker& e : options.events) {
    if (e.row < 0 || e.row >= static_cast<int>(rows.size())) continue;
    const double x = x_of(e.time), y = top + row_h * e.row;
    svg += "<g class=\"sync-event\" data-time=\"" + number_text(e.time) + "\" data-row=\"" + std::to_string(e.row) +
           "\" data-group=\"" + std::to_string(e.group) + "\"><title>" + escape(e.label) + " at " + svg_number(e.time) +
           " s (sync group " + std::to_string(e.group + 1) + (e.joint ? ", all members on this tick" : ", not joint") +
           ")</title><line x1=\"" + svg_number(x) + "\" y1=\"" + svg_number(y + 1) + "\" x2=\"" + svg_number(x) +
           "\" y2=\"" + svg_number(y + row_h - 1) + "\" stroke=\"black\" stroke-width=\"2\"" +
           (e.joint ? "" : " stroke-dasharray=\"3,2\"") + "/><text x=\"" + svg_number(x + 2) + "\" y=\"" +
           svg_number(y + 10) + "\" font-size=\"9\">SP" + std::to_string(e.group + 1) + "</text></g>\n";
  }
  // Time axis.
  const double ay = top + row_h * rows.size() + 6;
  svg += "<line x1=\"" + svg_number(left) + "\" y1=\"" + svg_number(ay) + "\" x2=\"" + svg_number(left + plot_w) +
         "\" y2=\"" + svg_number(ay) + "\" stroke=\"black\"/>\n";
  const double span = t1 - t0;
  const double step = span > 60 ? 10 : span > 20 ? 5 : span > 8 ? 2 : 1;
  for (double s = std::ceil(t0 / step) * step; s <= t1 + 1e-9; s += step) {
    svg += "<line x1=\"" + svg_number(x_of(s)) + "\" y1=\"" + svg_number(ay) + "\" x2=\"" + svg_number(x_of(s)) +
           "\" y2=\"" + svg_number(ay + 5) + "\" stroke=\"black\"/><text x=\"" + svg_number(x_of(s)) + "\" y=\"" +
           svg_number(ay + 18) + "\" text-anchor=\"middle\">" + svg_number(s) + "</text>\n";
  }
  svg += "<text x=\"" + svg_number(left + plot_w / 2) + "\" y=\"" + svg_number(ay + 32) +
         "\" text-anchor=\"middle\">time in s</text>\n";
  // Legend.
  double lx = left;
  const double ly = ay + 40;
  for (const auto& [mp, fill] : colours) {
    svg += "<rect x=\"" + svg_number(lx) + "\" y=\"" + svg_number(ly) + "\" width=\"12\" height=\"12\" fill=\"" + fill +
           "\"/>";
    svg += "<text x=\"" + svg_number(lx + 16) + "\" y=\"" + svg_number(ly + 11) + "\">" + escape(mp) + "</text>\n";
    lx += 30 + 7.0 * static_cast<double>(mp.size());
  }
  if (!options.events.empty()) {
    const double ey = ly + 22;
    svg += "<line x1=\"" + svg_number(left + 5) + "\" y1=\"" + svg_number(ey) + "\" x2=\"" + svg_number(left + 5) +
           "\" y2=\"" + svg_number(ey + 12) + "\" stroke=\"black\" stroke-width=\"2\"/><text x=\"" +
           svg_number(left + 14) + "\" y=\"" + svg_number(ey + 11) +
           "\">SPk: a switch along a member of sync group k (solid: every member flow switched on that tick; "
           "dashed: not)</text>\n";
  }
  svg += "</svg>\n";
  return svg;
}

std::vector<SyncMarker> sync_markers(const SkillModel& model, const ReproduceRun& run,
                                     const std::vector<SequenceGraph>& graphs, const SyncAnalysis& analysis) {
  // The MP name of a graph's MP id or a model's node (kNoMp / -1: a start, "").
  auto graph_mp = [&](int flow, int mp) { return mp < 0 ? std::string() : graphs[flow].mp_names[mp]; };
  auto node_mp = [&](int flow, int node) { return node < 0 ? std::string() : model.flows[flow].nodes[node].mp; };
  std::vector<SyncMarker> events;
  for (size_t g = 0; g < analysis.groups.size(); ++g) {
    std::map<int, bool> member_flows;  // flow -> switched along a member on the current tick
    for (const TransitionId& m : analysis.groups[g]) member_flows[m.flow] = false;
    const size_t first = events.size();
    for (const SwitchRecord& s : run.switches) {
      if (s.flow >= static_cast<int>(graphs.size()) || s.flow >= static_cast<int>(model.flows.size())) continue;
      for (const TransitionId& m : analysis.groups[g]) {
        if (m.flow != s.flow || graph_mp(m.flow, m.from) != node_mp(s.flow, s.from) ||
            graph_mp(m.flow, m.to) != node_mp(s.flow, s.to))
          continue;
        SyncMarker e;
        e.row = s.flow;
        e.time = s.time;
        e.group = static_cast<int>(g);
        e.label = model.flows[s.flow].name + ": " + (s.from < 0 ? std::string("start") : node_mp(s.flow, s.from)) +
                  " -> " + node_mp(s.flow, s.to);
        events.push_back(std::move(e));
        break;
      }
    }
    // Joint: every member flow has an event of this group on that tick.
    for (size_t i = first; i < events.size(); ++i) {
      std::map<int, bool> seen = member_flows;
      for (size_t j = first; j < events.size(); ++j)
        if (events[j].time == events[i].time) seen[events[j].row] = true;
      events[i].joint = std::all_of(seen.begin(), seen.end(), [](const auto& f) { return f.second; });
    }
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const SyncMarker& a, const SyncMarker& b) { return a.time < b.time; });
  return events;
}

}  // namespace seqsync::eval
