#include "seqsync/eval/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "seqsync/eval/activation_chart.hpp"
#include "seqsync/eval/view.hpp"
#include "seqsync/learn/graph_dot.hpp"

namespace seqsync::eval {

namespace {

std::string escape(const std::string& s) { return xml_escape(s); }

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

std::string base64(const std::vector<unsigned char>& data) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  for (size_t i = 0; i < data.size(); i += 3) {
    const unsigned v =
        (data[i] << 16) | (i + 1 < data.size() ? data[i + 1] << 8 : 0) | (i + 2 < data.size() ? data[i + 2] : 0);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < data.size() ? table[(v >> 6) & 63] : '=';
    out += i + 2 < data.size() ? table[v & 63] : '=';
  }
  return out;
}

// Graphviz `dot -Tsvg`, or the DOT source when dot is missing or fails.
std::string dot_svg(const std::string& dot) {
  namespace fs = std::filesystem;
  const fs::path tmp = fs::temp_directory_path() / ("seqsync-graph-" + std::to_string(::getpid()) + "-" +
                                                    std::to_string(reinterpret_cast<std::uintptr_t>(&dot)) + ".dot");
  { std::ofstream(tmp) << dot; }
  std::string svg;
  if (FILE* p = ::popen(("dot -Tsvg '" + tmp.string() + "' 2>/dev/null").c_str(), "r")) {
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0) svg.append(buf, n);
    if (::pclose(p) != 0) svg.clear();
  }
  std::error_code ec;
  fs::remove(tmp, ec);
  const size_t start = svg.find("<svg");
  if (start == std::string::npos) return "<pre class=\"dot\">" + escape(dot) + "</pre>";
  return svg.substr(start);
}

std::string approach_table(const EvalResult& r) {
  std::string h =
      "<table class=\"results\"><tr><th>approach</th><th>successes</th><th>rate</th><th>95% Wilson</th>"
      "<th>p vs sync (Fisher)</th><th>early</th><th>late</th><th>wrong successor</th><th>async SP</th><th>stuck</th>"
      "<th>max sync gap (ticks)</th><th>failures</th></tr>\n";
  const std::map<std::string, double> p = versus_sync(r);
  for (const auto& name : r.config.approaches) {
    const ApproachSummary& s = r.approaches.at(name);
    const auto [lo, hi] = wilson95(s.successes, s.trials);
    const auto pv = p.find(name);
    std::string failures;
    for (const auto& [reason, n] : s.failures) failures += escape(reason) + " " + std::to_string(n) + "<br>";
    const auto& e = s.error_cases;
    h += "<tr><td>" + escape(name) + "</td><td>" + std::to_string(s.successes) + "/" + std::to_string(s.trials) +
         "</td><td>" + fmt("%.0f%%", 100 * s.rate()) + "</td><td>[" + fmt("%.0f%%", 100 * lo) + ", " +
         fmt("%.0f%%", 100 * hi) + "]</td><td>" + (pv == p.end() ? std::string("-") : fmt("%.2g", pv->second)) +
         "</td><td>" + std::to_string(e.early) + "</td><td>" + std::to_string(e.late) + "</td><td>" +
         std::to_string(e.wrong_successor) + "</td><td>" + std::to_string(e.async_sync_point) + "</td><td>" +
         std::to_string(e.stuck) + "</td><td>" + std::to_string(s.sync_gap_max) +
         (s.sync_gaps_missing > 0 ? " (" + std::to_string(s.sync_gaps_missing) + " missing)" : "") + "</td><td>" +
         failures + "</td></tr>\n";
  }
  return h + "</table>\n";
}

}  // namespace

std::string sync_table_html(const std::vector<SequenceGraph>& graphs, const SyncAnalysis& an, int fa, int fb,
                            bool variances) {
  const SyncMatrix m = sync_matrix(an, fa, fb);
  std::string h = "<table class=\"sync\"><caption>" + std::string(variances ? "variance in s&sup2;" : "mean in s") +
                  " (rows: " + escape(graphs[fa].flow_name) + ", columns: " + escape(graphs[fb].flow_name) +
                  ")</caption><tr><th></th>";
  for (const auto& c : m.cols) h += "<th>" + escape(entered_label(graphs[fb], c)) + "</th>";
  h += "</tr>\n";
  for (size_t r = 0; r < m.rows.size(); ++r) {
    h += "<tr><th>" + escape(entered_label(graphs[fa], m.rows[r])) + "</th>";
    for (size_t c = 0; c < m.cols.size(); ++c) {
      const TransitionPair* p = m.cell(r, c);
      if (p == nullptr) {
        h += "<td></td>";
        continue;
      }
      h += std::string("<td") + (p->sync ? " class=\"sp\"" : "") + ">" +
           fmt("%.3f", variances ? p->variance : p->mean) + "</td>";
    }
    h += "</tr>\n";
  }
  return h + "</table>\n";
}

std::string report_html(const std::vector<SceneReport>& scenes, const std::string& title) {
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + escape(title) +
      "</title>\n<style>\n"
      "body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}\n"
      "table{border-collapse:collapse;margin:0.6em 0}td,th{border:1px solid #bbb;padding:3px 7px;text-align:right}\n"
      "th{background:#f0f0f0}td.sp{background:#9be09b;font-weight:bold}caption{text-align:left;font-style:italic}\n"
      ".tables{display:flex;gap:2em;flex-wrap:wrap}.pictures{display:flex;gap:1em;flex-wrap:wrap}\n"
      "figure{margin:0}figcaption{font-size:90%;color:#555}pre.dot{background:#f8f8f8;padding:0.5em}\n"
      "</style></head><body>\n<h1>" +
      escape(title) +
      "</h1>\n"
      "<p>Generated by seqsync: teach, segment, synchronisation points, learn every approach, reproduce in "
      "closed loop, evaluate. Synchronisation points (SPs) are highlighted in green.</p>\n";
  for (const SceneReport& s : scenes) {
    h += "<h2>The " + escape(s.scene) + " scene</h2>\n<p>" + std::to_string(s.demonstrations) +
         " demonstrations by the " + (s.eval.config.teacher == sim::TeacherKind::human ? "human-like" : "scripted") +
         " teacher.</p>\n";
    h += "<h3>Synchronisation points (teacher's labels)</h3>\n<div class=\"tables\">" +
         sync_table_html(s.graphs, s.analysis, 0, 1, false) + sync_table_html(s.graphs, s.analysis, 0, 1, true) +
         "</div>\n";
    if (!s.segmented_graphs.empty()) {
      h += "<h3>Synchronisation points (Segmenter's labels)</h3>\n<div class=\"tables\">" +
           sync_table_html(s.segmented_graphs, s.segmented_analysis, 0, 1, false) +
           sync_table_html(s.segmented_graphs, s.segmented_analysis, 0, 1, true) + "</div>\n";
      h += "<table><tr><th>flow</th><th>label accuracy</th><th>median timing error (s)</th><th>max "
           "(s)</th><th>boundary F1</th></tr>\n";
      for (const FlowScore& f : s.segmentation.flows) {
        h += "<tr><td>" + escape(f.flow) + "</td><td>" + fmt("%.1f%%", 100 * f.accuracy) + "</td><td>" +
             fmt("%.3f", f.timing.median) + "</td><td>" + fmt("%.3f", f.timing.max) + "</td><td>" + fmt("%.3f", f.f1) +
             "</td></tr>\n";
      }
      h += "</table>\n";
    }
    if (s.models.count("sync"))
      h += "<h3>Sequence graphs (sync model)</h3>\n" + dot_svg(graph_dot(s.models.at("sync")));
    h += "<h3>Closed-loop activations</h3>\n<p>Start offsets:";
    for (size_t c = 0; c < s.run_offsets.size(); ++c) h += " " + fmt("%.2f s", s.run_offsets[c]);
    h += ".</p>\n";
    for (const auto& name : s.approaches) {
      if (!s.runs.count(name)) continue;
      const ReproduceRun& run = s.runs.at(name);
      const SkillModel& model = s.models.at(name);
      std::vector<ActivationRow> rows;
      for (size_t c = 0; c < model.flows.size(); ++c) {
        ActivationRow row;
        row.flow = model.flows[c].name;
        for (const auto& n : model.flows[c].nodes) row.mps.push_back(n.mp);
        row.nodes = run.nodes[c];
        rows.push_back(std::move(row));
      }
      const std::string verdict = run.outcome.success() ? "success" : std::string("failure: ") + run.outcome.reason;
      h += activation_svg(run.t, rows, name + " (" + verdict + ")");
    }
    auto pictures = [&](const std::string& heading, const std::vector<ScenePicture>& list) {
      if (list.empty()) return;
      h += "<h3>" + escape(heading) + "</h3>\n<div class=\"pictures\">";
      for (const ScenePicture& p : list)
        h += "<figure><img alt=\"" + escape(p.caption) + "\" src=\"data:image/png;base64," + base64(p.png) +
             "\"><figcaption>" + escape(p.caption) + "</figcaption></figure>\n";
      h += "</div>\n";
    };
    if (!s.replay.empty()) h += "<h3>3D replay of the sync run</h3>\n" + s.replay;
    pictures("The sync model at key moments", s.pictures);
    h += "<h3>Evaluation over " + std::to_string(s.eval.config.trials) +
         " trials</h3>\n<p>Each trial teaches a fresh set, learns every "
         "approach from it and reproduces with one flow starting up to " +
         fmt("%.1f", s.eval.config.max_start_offset) + " s late (none for combination) and " +
         fmt("%.0f", 1000 * s.eval.config.noise) + " mm of sensor noise.</p>\n" + approach_table(s.eval);
    pictures("One failed trial per approach (the end of the run, as it failed)", s.failure_pictures);
  }
  if (std::any_of(scenes.begin(), scenes.end(), [](const SceneReport& s) { return !s.replay.empty(); }))
    h += replay_styles() + replay_scripts();  // three.js and the player, once
  return h + "</body></html>\n";
}

}  // namespace seqsync::eval
