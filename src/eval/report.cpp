#include "seqsync/eval/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "seqsync/eval/activation_chart.hpp"
#include "seqsync/eval/result_columns.hpp"
#include "seqsync/eval/run_folder.hpp"
#include "seqsync/eval/switch_score_chart.hpp"
#include "seqsync/eval/sync_histogram.hpp"
#include "seqsync/eval/trajectory_chart.hpp"
#include "seqsync/eval/view.hpp"
#include "seqsync/learn/graph_dot.hpp"
#include "seqsync/version.hpp"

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

// The results table's headings and, next to it, the legend of every column (result_columns.hpp).
std::string approach_table(const EvalResult& r) {
  std::string h = "<table class=\"results\"><tr>";
  for (const ResultColumn& c : result_columns())
    if (*c.report != '\0') h += "<th data-column=\"" + std::string(c.id) + "\">" + escape(c.report) + "</th>";
  h += "</tr>\n";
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

std::string columns_legend() {
  std::string h = "<dl class=\"legend\">";
  for (const ResultColumn& c : result_columns())
    if (*c.report != '\0')
      h += "<dt data-column=\"" + std::string(c.id) + "\">" + escape(c.report) + "</dt><dd>" + escape(c.description) +
           "</dd>";
  return h + "</dl>\n";
}

// "left 0.00 s, right 1.00 s": start offsets named by flow.
std::string offsets_text(const std::vector<double>& offsets, const std::vector<std::string>& flows) {
  std::string out;
  for (size_t c = 0; c < offsets.size(); ++c)
    out += (c ? ", " : "") + (c < flows.size() ? escape(flows[c]) : "flow " + std::to_string(c)) + " " +
           fmt("%.2f s", offsets[c]);
  return out;
}

// The scene's flow names (from the demonstrations, else a model).
std::vector<std::string> flow_names(const SceneReport& s) {
  std::vector<std::string> flows;
  for (const FlowSpec& f : s.demos.task.flows) flows.push_back(f.name);
  if (flows.empty() && !s.models.empty())
    for (const ModelFlow& f : s.models.begin()->second.flows) flows.push_back(f.name);
  return flows;
}

// The Segmenter's graphs with each MP named with the teacher's MP it matches: "wam_mp0 (Init)".
std::vector<SequenceGraph> with_matched_names(std::vector<SequenceGraph> graphs,
                                              const std::vector<std::vector<std::string>>& matched) {
  for (size_t c = 0; c < graphs.size() && c < matched.size(); ++c)
    for (size_t k = 0; k < graphs[c].mp_names.size() && k < matched[c].size(); ++k)
      if (!matched[c][k].empty()) graphs[c].mp_names[k] += " (" + matched[c][k] + ")";
  return graphs;
}

// Per trial, collapsed: its seed, start offsets, and per approach the outcome, reason, time, error
// cases and switches.
std::string trial_details(const EvalResult& r, const std::vector<std::string>& flows) {
  std::string h = "<div class=\"trials\">\n";
  size_t i = 0;
  while (i < r.runs.size()) {
    size_t j = i;
    while (j < r.runs.size() && r.runs[j].trial == r.runs[i].trial) ++j;
    const int trial = r.runs[i].trial;
    int failed = 0;
    for (size_t k = i; k < j; ++k) failed += r.runs[k].success ? 0 : 1;
    h += "<details class=\"trial\" data-trial=\"" + std::to_string(trial) + "\"><summary>trial " +
         std::to_string(trial) + " (seed " + std::to_string(trial_seed(r.config.seed, trial)) +
         "): " + std::to_string(j - i - failed) + " of " + std::to_string(j - i) + " approaches succeeded";
    if (failed > 0) {
      h += "; failed:";
      for (size_t k = i; k < j; ++k)
        if (!r.runs[k].success) h += " " + escape(r.runs[k].approach) + " (" + escape(r.runs[k].reason) + ")";
    }
    h += "</summary>\n<table class=\"trial-runs\"><tr><th>approach</th><th>start offsets</th><th>outcome</th>"
         "<th>reason</th><th>time (s)</th><th>early</th><th>late</th><th>wrong successor</th><th>async SP</th>"
         "<th>stuck</th><th>switches</th></tr>\n";
    for (size_t k = i; k < j; ++k) {
      const TrialRun& t = r.runs[k];
      const ErrorCases& e = t.error_cases;
      h += "<tr data-approach=\"" + escape(t.approach) + "\"><td>" + escape(t.approach) + "</td><td>" +
           (t.start_offsets.empty() ? std::string("all together") : offsets_text(t.start_offsets, flows)) +
           "</td><td>" + (t.success ? "success" : "failure") + "</td><td>" + escape(t.reason) + "</td><td>" +
           fmt("%.2f", t.time) + "</td><td>" + std::to_string(e.early) + "</td><td>" + std::to_string(e.late) +
           "</td><td>" + std::to_string(e.wrong_successor) + "</td><td>" + std::to_string(e.async_sync_point) +
           "</td><td>" + std::to_string(e.stuck) + "</td><td>" + std::to_string(t.switches) + "</td></tr>\n";
    }
    h += "</table></details>\n";
    i = j;
  }
  return h + "</div>\n";
}

// Per SP of the teacher's labels (and the nearest non-SP pairs): the histogram of its switches'
// start-time differences with the thresholds that made it one.
std::string sync_histograms_html(const SceneReport& s) {
  const std::vector<const TransitionPair*> pairs = histogram_pairs(s.analysis);
  if (pairs.empty()) return "";
  std::string h =
      "<h3>Why these synchronisation points</h3>\n<p>Per pair of transitions, the start-time differences over the "
      "demonstrations: a pair is an SP when |mean| is below the threshold (dashed orange lines) and the variance "
      "below its threshold (the green band shows mean &plusmn; &radic;threshold); SPs first, then the nearest "
      "misses.</p>\n<div class=\"histograms\">";
  for (const TransitionPair* p : pairs) h += sync_histogram_svg(*p, s.graphs, s.analysis.config);
  return h + "</div>\n";
}

// The sync run's classifier confidence: per flow, its active classifier's switch score over time.
std::string switch_scores_html(const SceneReport& s, double t_end) {
  const auto run = s.runs.find("sync");
  const auto model = s.models.find("sync");
  if (run == s.runs.end() || model == s.models.end() || run->second.switch_scores.empty()) return "";
  std::vector<ScoreRow> rows;
  for (size_t c = 0; c < model->second.flows.size() && c < run->second.switch_scores.size(); ++c) {
    ScoreRow row;
    row.flow = model->second.flows[c].name;
    row.score = run->second.switch_scores[c];
    for (const SwitchRecord& r : run->second.switches)
      if (r.flow == static_cast<int>(c) && r.from >= 0) row.switch_times.push_back(r.time);
    rows.push_back(std::move(row));
  }
  return "<h4>The sync run's classifiers</h4>\n<p>Per flow, the switch score of the active MP's classifier at "
         "every tick (the logistic of its margin for switching over staying: above 0.5 it chooses to switch; a "
         "switch at a sync group or an order constraint may then wait for the other flow).</p>\n" +
         switch_score_svg(run->second.t, rows, "sync: switch score", t_end);
}

std::string provenance_html(const ReportProvenance& p) {
  if (p.version.empty() && p.command.empty()) return "";
  return "<table class=\"provenance\"><tr><th>seqsync version</th><td data-field=\"version\">" + escape(p.version) +
         "</td></tr><tr><th>command</th><td data-field=\"command\"><code>" + escape(p.command) +
         "</code></td></tr><tr><th>seed</th><td data-field=\"seed\">" + std::to_string(p.seed) +
         " (each evaluation trial's own seed is in its row below)</td></tr><tr><th>date (UTC)</th><td "
         "data-field=\"date\">" +
         escape(p.date) + "</td></tr><tr><th>machine</th><td data-field=\"machine\">" + escape(p.machine) +
         "</td></tr></table>\n";
}

}  // namespace

ReportProvenance current_provenance(std::uint64_t seed) {
  ReportProvenance p;
  p.version = kVersion;
  p.seed = seed;
  {  // NUL-separated arguments; each quoted when it holds anything a shell would split or expand
    std::ifstream in("/proc/self/cmdline", std::ios::binary);
    std::string arg;
    while (std::getline(in, arg, '\0')) {
      const bool plain = !arg.empty() && arg.find_first_not_of(
                                             "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                             "0123456789_-+=.,/:@%") == std::string::npos;
      std::string quoted = "'";
      for (char ch : arg) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
      p.command += (p.command.empty() ? "" : " ") + (plain ? arg : quoted + "'");
    }
  }
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char date[32];
  std::strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%SZ", &utc);
  p.date = date;
  char host[256] = "";
  if (::gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  std::string cpu;
  {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("model name", 0) == 0) {
        const size_t colon = line.find(':');
        if (colon != std::string::npos) cpu = line.substr(line.find_first_not_of(' ', colon + 1));
        break;
      }
  }
  p.machine = std::string(host[0] ? host : "unknown host") + ", " +
              std::to_string(std::thread::hardware_concurrency()) + " cores" + (cpu.empty() ? "" : ", " + cpu);
  return p;
}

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

std::string report_html(const std::vector<SceneReport>& scenes, const std::string& title,
                        const ReportProvenance& provenance) {
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + escape(title) +
      "</title>\n<style>\n"
      "body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}\n"
      "table{border-collapse:collapse;margin:0.6em 0}td,th{border:1px solid #bbb;padding:3px 7px;text-align:right}\n"
      "th{background:#f0f0f0}td.sp{background:#9be09b;font-weight:bold}caption{text-align:left;font-style:italic}\n"
      ".tables{display:flex;gap:2em;flex-wrap:wrap}.pictures{display:flex;gap:1em;flex-wrap:wrap}\n"
      "figure{margin:0}figcaption{font-size:90%;color:#555}pre.dot{background:#f8f8f8;padding:0.5em}\n"
      "dl.legend{font-size:90%;display:grid;grid-template-columns:max-content auto;gap:2px 1em}dl.legend dt{"
      "font-weight:bold}dl.legend dd{margin:0}table.provenance td,table.provenance th{text-align:left}\n"
      "details.trial summary{cursor:pointer}.histograms{display:flex;gap:1em;flex-wrap:wrap}\n"
      "</style></head><body>\n<h1>" +
      escape(title) +
      "</h1>\n"
      "<p>Generated by seqsync: teach, segment, synchronisation points, learn every approach, reproduce in "
      "closed loop, evaluate. Synchronisation points (SPs) are highlighted in green.</p>\n" +
      provenance_html(provenance);
  for (const SceneReport& s : scenes) {
    h += "<h2>The " + escape(s.scene) + " scene</h2>\n<p>" + std::to_string(s.demonstrations) +
         " demonstrations by the " + (s.eval.config.teacher == sim::TeacherKind::human ? "human-like" : "scripted") +
         " teacher.</p>\n";
    h += "<h3>Synchronisation points (teacher's labels)</h3>\n<div class=\"tables\">" +
         sync_table_html(s.graphs, s.analysis, 0, 1, false) + sync_table_html(s.graphs, s.analysis, 0, 1, true) +
         "</div>\n";
    h += sync_histograms_html(s);
    if (s.demos.labelled())
      h += "<h3>Trajectories of the demonstrations</h3>\n<p>Every hand and object over the " +
           std::to_string(s.demos.demos.size()) +
           " demonstrations, in the plane of its two coordinates that move most, coloured by the MP its flow "
           "ran.</p>\n" +
           trajectory_svg(s.demos);
    if (!s.segmented_graphs.empty()) {
      const std::vector<SequenceGraph> named = with_matched_names(s.segmented_graphs, s.segmented_matched);
      h += "<h3>Synchronisation points (Segmenter's labels)</h3>\n<p>The Segmenter's MPs with the teacher's MP "
           "each matches in brackets (the matching of <code>seqsync segment-score</code>).</p>\n<div "
           "class=\"tables\">" +
           sync_table_html(named, s.segmented_analysis, 0, 1, false) +
           sync_table_html(named, s.segmented_analysis, 0, 1, true) + "</div>\n";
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
    const std::vector<std::string> flows = flow_names(s);
    const bool together = std::any_of(s.approaches.begin(), s.approaches.end(), [](const std::string& name) {
      Approach a{};
      return parse_approach(name, a) && !starts_flows_apart(a);
    });
    h += "<h3>Closed-loop activations</h3>\n<p class=\"start-offsets\">Start offsets: " +
         offsets_text(s.run_offsets, flows) + (together ? " (combination starts all flows together)" : "") +
         ". Every chart has the time axis of the longest run; SPk marks a switch along sync group k of the "
         "teacher's labels.</p>\n";
    // One time axis for the scene: the longest run's.
    double t_end = 0.0;
    for (const auto& [name, run] : s.runs)
      if (!run.t.empty()) t_end = std::max(t_end, run.t.back());
    for (const auto& name : s.approaches) {
      if (!s.runs.count(name)) continue;
      const ReproduceRun& run = s.runs.at(name);
      const SkillModel& model = s.models.at(name);
      const std::vector<ActivationRow> rows = activation_rows(model, run);
      const std::string verdict = run.outcome.success() ? "success" : std::string("failure: ") + run.outcome.reason;
      ActivationOptions chart;
      chart.t_end = t_end;
      chart.events = sync_markers(model, run, s.graphs, s.analysis);
      h += activation_svg(run.t, rows, name + " (" + verdict + ")", chart);
    }
    h += switch_scores_html(s, t_end);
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
         fmt("%.0f", 1000 * s.eval.config.noise) + " mm of sensor noise.</p>\n" + approach_table(s.eval) +
         columns_legend() + "<h4>Every trial (click to open)</h4>\n" + trial_details(s.eval, flows);
    pictures("One failed trial per approach (the end of the run, as it failed)", s.failure_pictures);
  }
  if (std::any_of(scenes.begin(), scenes.end(), [](const SceneReport& s) { return !s.replay.empty(); }))
    h += replay_styles() + replay_scripts();  // three.js and the player, once
  return h + "</body></html>\n";
}

}  // namespace seqsync::eval
