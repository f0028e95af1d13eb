// The report of a small demo (the simple scene, 4 demonstrations, 2 trials, sync and local: local
// fails there, breaking the order), checked against the demo's own result data: issue 16's report
// items, one test each.
#include "seqsync/eval/report.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <thread>

#include "../file_util.hpp"
#include "seqsync/data/text_fields.hpp"
#include "seqsync/eval/demo.hpp"
#include "seqsync/eval/result_columns.hpp"
#include "seqsync/version.hpp"

namespace seqsync::eval {
namespace {

namespace fs = std::filesystem;

struct Demo {
  DemoResult result;
  std::string html;
};

// One demo for every test of this file (a few seconds).
const Demo& demo() {
  static const Demo d = [] {
    DemoConfig config;
    config.scenes = {"simple"};
    config.demos = 4;
    config.trials = 2;
    config.threads = 1;
    config.approaches = {"sync", "local"};
    const fs::path out = fs::temp_directory_path() / ("seqsync_report_test_" + std::to_string(::getpid()));
    Demo demo;
    demo.result = run_demo(config, out, true);
    demo.html = test::read(demo.result.report);
    fs::remove_all(out);
    return demo;
  }();
  return d;
}

std::vector<std::string> all(const std::string& s, const std::string& pattern, int group = 1) {
  std::vector<std::string> out;
  const std::regex re(pattern);
  for (auto it = std::sregex_iterator(s.begin(), s.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[group]);
  return out;
}

// The <svg ...>...</svg> elements of a class, in order.
std::vector<std::string> svgs(const std::string& html, const std::string& cls) {
  std::vector<std::string> out;
  for (size_t p = html.find("<svg"); p != std::string::npos; p = html.find("<svg", p + 1)) {
    const size_t tag_end = html.find('>', p);
    if (html.substr(p, tag_end - p).find("class=\"" + cls + "\"") == std::string::npos) continue;
    out.push_back(html.substr(p, html.find("</svg>", p) + 6 - p));
  }
  return out;
}

TEST(ReportTest, ActivationChartsShareTheLongestRunsTimeAxis) {
  const SceneReport& s = demo().result.scenes.at(0);
  double longest = 0.0;
  for (const auto& [name, run] : s.runs) longest = std::max(longest, run.t.back());
  const std::vector<std::string> charts = svgs(demo().html, "activation-chart");
  ASSERT_EQ(charts.size(), s.runs.size());
  // The runs differ in length (local fails early or times out), their axes do not.
  std::set<double> ends;
  for (const auto& [name, run] : s.runs) ends.insert(run.t.back());
  EXPECT_GT(ends.size(), 1u);
  for (const std::string& chart : charts) {
    EXPECT_EQ(std::stod(all(chart, "data-t1=\"([^\"]+)\"").at(0)), longest);
    EXPECT_EQ(std::stod(all(chart, "data-t0=\"([^\"]+)\"").at(0)), 0.0);
  }
}

// The markers of the sync run are at its switches into the teacher's SP (simple: AboveHead, both
// arms), joint (the gate switches them on one tick); the local run's are where it switched, if at all.
TEST(ReportTest, SyncEventsMarkedAtTheSyncSwitches) {
  const SceneReport& s = demo().result.scenes.at(0);
  ASSERT_FALSE(s.analysis.groups.empty());
  const std::vector<std::string> charts = svgs(demo().html, "activation-chart");
  const ReproduceRun& run = s.runs.at("sync");
  const SkillModel& model = s.models.at("sync");
  std::multiset<std::pair<int, double>> expected;  // (flow, time) of the switches entering AboveHead
  for (const SwitchRecord& r : run.switches)
    if (r.from >= 0 && model.flows[r.flow].nodes[r.to].mp == "AboveHead") expected.insert({r.flow, r.time});
  ASSERT_EQ(expected.size(), 2u);
  EXPECT_EQ(expected.begin()->second, std::prev(expected.end())->second);  // one tick
  std::multiset<std::pair<int, double>> marked;
  const std::string& chart = charts.at(0);  // approaches in order: sync first
  const std::regex event("class=\"sync-event\" data-time=\"([^\"]+)\" data-row=\"([0-9]+)\"");
  for (auto it = std::sregex_iterator(chart.begin(), chart.end(), event); it != std::sregex_iterator(); ++it)
    marked.insert({std::stoi((*it)[2]), std::stod((*it)[1])});
  EXPECT_EQ(marked, expected);
  EXPECT_EQ(chart.find("stroke-dasharray"), std::string::npos);  // joint: solid
  // Every chart has the events' legend.
  for (const std::string& c : charts) EXPECT_NE(c.find("SPk:"), std::string::npos);
}

TEST(ReportTest, StartOffsetsNamedByFlow) {
  const SceneReport& s = demo().result.scenes.at(0);
  char expected[128];
  std::snprintf(expected, sizeof(expected), "Start offsets: left %.2f s, right %.2f s", s.run_offsets.at(0),
                s.run_offsets.at(1));
  EXPECT_NE(demo().html.find(expected), std::string::npos) << expected;
}

// Every column heading of the results table has its legend entry, with result_columns()' words.
TEST(ReportTest, LegendForEveryResultsColumn) {
  const std::string& html = demo().html;
  const size_t table = html.find("<table class=\"results\">");
  ASSERT_NE(table, std::string::npos);
  const std::string header = html.substr(table, html.find("</tr>", table) - table);
  const std::vector<std::string> columns = all(header, "<th data-column=\"([^\"]+)\">");
  EXPECT_EQ(columns.size(), all(header, "<th").size());
  EXPECT_GE(columns.size(), 10u);
  const size_t legend = html.find("<dl class=\"legend\">", table);
  ASSERT_NE(legend, std::string::npos);
  const std::string dl = html.substr(legend, html.find("</dl>", legend) - legend);
  EXPECT_EQ(all(dl, "<dt data-column=\"([^\"]+)\">"), columns);
  for (const ResultColumn& c : result_columns()) {
    if (*c.report != '\0') {
      EXPECT_NE(dl.find(xml_escape(c.description)), std::string::npos) << c.id;
    }
  }
  for (const char* id : {"early", "late", "wrong_successor", "async_sync_point", "stuck", "wilson95", "p_vs_sync"})
    EXPECT_NE(std::find(columns.begin(), columns.end(), id), columns.end()) << id;
}

TEST(ReportTest, TrajectoriesColouredByMp) {
  const SceneReport& s = demo().result.scenes.at(0);
  const std::vector<std::string> charts = svgs(demo().html, "trajectory-chart");
  ASSERT_EQ(charts.size(), 1u);
  // Segments of each hand: one per label run of its flow over the demonstrations (from the set).
  for (size_t c = 0; c < s.demos.task.flows.size(); ++c) {
    const std::string& flow = s.demos.task.flows[c].name;
    int runs = 0;
    for (const Demonstration& d : s.demos.demos)
      for (size_t i = 0; i < d.labels[c].size(); ++i) runs += i == 0 || d.labels[c][i] != d.labels[c][i - 1];
    const size_t panel = charts[0].find("data-position=\"" + flow + "\"");
    ASSERT_NE(panel, std::string::npos) << flow;
    const std::string g = charts[0].substr(panel, charts[0].find("</g>", panel) - panel);
    EXPECT_EQ(static_cast<int>(all(g, "class=\"mp-segment\"()").size()), runs) << flow;
  }
  // One colour per MP name, the legend's.
  std::map<std::string, std::string> legend;
  const std::regex entry("class=\"legend-entry\" data-mp=\"([^\"]+)\"><rect [^>]*fill=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(charts[0].begin(), charts[0].end(), entry); it != std::sregex_iterator(); ++it)
    legend[(*it)[1]] = (*it)[2];
  EXPECT_EQ(legend.size(), 4u);  // Init, FrontOfChest, AboveHead, Sideways
  const std::regex segment("class=\"mp-segment\" data-mp=\"([^\"]+)\"[^>]*stroke=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(charts[0].begin(), charts[0].end(), segment); it != std::sregex_iterator(); ++it)
    EXPECT_EQ((*it)[2], legend.at((*it)[1]));
}

TEST(ReportTest, HistogramPerSpWithOneCountPerDemonstration) {
  const SceneReport& s = demo().result.scenes.at(0);
  const std::vector<std::string> charts = svgs(demo().html, "sync-histogram");
  int sps = 0;
  for (const TransitionPair& p : s.analysis.pairs) sps += p.sync ? 1 : 0;
  ASSERT_GE(sps, 1);
  int drawn_sps = 0;
  for (const std::string& chart : charts) {
    if (chart.find("data-sp=\"1\"") == std::string::npos) continue;
    ++drawn_sps;
    int total = 0;
    for (const std::string& n : all(chart, "class=\"bar\" data-count=\"([0-9]+)\"")) total += std::stoi(n);
    EXPECT_EQ(total, s.demonstrations);  // the SP's switches occur once in every demonstration
    EXPECT_EQ(all(chart, "class=\"mean-threshold\"()").size(), 2u);
    EXPECT_NE(chart.find("class=\"variance-band\""), std::string::npos);
  }
  EXPECT_EQ(drawn_sps, sps);
}

TEST(ReportTest, SwitchScoresOfTheSyncRun) {
  const SceneReport& s = demo().result.scenes.at(0);
  const ReproduceRun& run = s.runs.at("sync");
  ASSERT_EQ(run.switch_scores.size(), 2u);
  for (const auto& scores : run.switch_scores) {
    ASSERT_EQ(scores.size(), run.t.size());
    for (double v : scores) {
      if (!std::isnan(v)) {
        EXPECT_TRUE(v >= 0.0 && v <= 1.0) << v;
      }
    }
  }
  // Each flow's score is above 0.5 at the tick before a switch, when its classifier chose it (a
  // gated switch may wait, but the decision came first), and below it most of the time.
  for (const SwitchRecord& r : run.switches) {
    if (r.from < 0) continue;
    ASSERT_GT(r.tick, 0);
    EXPECT_GT(run.switch_scores[r.flow][r.tick], 0.5) << r.flow << " at " << r.time;
  }
  const std::vector<std::string> charts = svgs(demo().html, "switch-score-chart");
  ASSERT_EQ(charts.size(), 1u);
  EXPECT_EQ(all(charts[0], "class=\"switch-score\" data-flow=\"(left|right)\"").size() >= 2, true);
  EXPECT_EQ(std::stod(all(charts[0], "data-t1=\"([^\"]+)\"").at(0)),
            std::stod(all(svgs(demo().html, "activation-chart").at(0), "data-t1=\"([^\"]+)\"").at(0)));
  EXPECT_EQ(s.runs.at("local").switch_scores.size(), 0u);  // recorded for the sync run only
}

TEST(ReportTest, PicturesOfAFailedTrialOfEachFailingApproach) {
  const SceneReport& s = demo().result.scenes.at(0);
  if (s.pictures.empty()) GTEST_SKIP() << "no off-screen OpenGL here: the report has no pictures";
  std::set<std::string> failing;
  for (const TrialRun& r : s.eval.runs)
    if (!r.success) failing.insert(r.approach);
  ASSERT_FALSE(failing.empty());  // local breaks the simple task's order
  ASSERT_EQ(s.failure_pictures.size(), failing.size());
  for (const ScenePicture& p : s.failure_pictures) {
    const std::string approach = p.caption.substr(0, p.caption.find(','));
    EXPECT_EQ(failing.count(approach), 1u) << p.caption;
    const auto run = std::find_if(s.eval.runs.begin(), s.eval.runs.end(),
                                  [&](const TrialRun& r) { return r.approach == approach && !r.success; });
    EXPECT_NE(p.caption.find(run->reason), std::string::npos) << p.caption;  // labelled with its reason
    EXPECT_NE(demo().html.find(xml_escape(p.caption)), std::string::npos);
  }
}

TEST(ReportTest, TrialRowsOpenTheirDetails) {
  const SceneReport& s = demo().result.scenes.at(0);
  const std::string& html = demo().html;
  const std::vector<std::string> trials = all(html, "<details class=\"trial\" data-trial=\"([0-9]+)\"([^>]*)>", 1);
  EXPECT_EQ(trials, (std::vector<std::string>{"0", "1"}));
  EXPECT_TRUE(all(html, "<details class=\"trial\"[^>]* open").empty());  // collapsed
  for (const TrialRun& r : s.eval.runs) {
    const size_t d = html.find("<details class=\"trial\" data-trial=\"" + std::to_string(r.trial) + "\"");
    const std::string details = html.substr(d, html.find("</details>", d) - d);
    EXPECT_NE(details.find("seed " + std::to_string(trial_seed(s.eval.config.seed, r.trial))), std::string::npos);
    const size_t row = details.find("<tr data-approach=\"" + r.approach + "\">");
    ASSERT_NE(row, std::string::npos);
    const std::string tr = details.substr(row, details.find("</tr>", row) - row);
    char offsets[96];
    std::snprintf(offsets, sizeof(offsets), "left %.2f s, right %.2f s", r.start_offsets.at(0), r.start_offsets.at(1));
    EXPECT_NE(tr.find(offsets), std::string::npos) << tr;
    EXPECT_NE(tr.find(r.success ? "<td>success</td>" : "<td>failure</td><td>" + r.reason + "</td>"), std::string::npos)
        << tr;
    // The last cell: switches, counted from the run's own kind of record.
    EXPECT_NE(tr.find("<td>" + std::to_string(r.switches) + "</td>"), std::string::npos);
    EXPECT_GT(r.switches, 0);
  }
}

TEST(ReportTest, ProvenanceVersionCommandSeedDateMachine) {
  const std::string& html = demo().html;
  auto field = [&](const std::string& name) {
    const std::vector<std::string> v = all(html, "<td data-field=\"" + name + "\">(.*?)</td>");
    return v.empty() ? std::string("(missing)") : v[0];
  };
  EXPECT_EQ(field("version"), kVersion);
  EXPECT_NE(field("command").find("report_test"), std::string::npos) << field("command");  // this program
  EXPECT_EQ(field("seed").rfind("1 ", 0), 0u);
  EXPECT_TRUE(std::regex_match(field("date"), std::regex("20[0-9]{2}-[01][0-9]-[0-3][0-9]T[0-9:]{8}Z")))
      << field("date");
  EXPECT_NE(field("machine").find(std::to_string(std::thread::hardware_concurrency()) + " cores"), std::string::npos);
}

// The Segmenter's MPs carry the teacher's names they match: "left_mp0 (Init)".
TEST(ReportTest, SegmenterTablesShowMatchedNames) {
  const SceneReport& s = demo().result.scenes.at(0);
  const std::string& html = demo().html;
  const size_t part = html.find("Synchronisation points (Segmenter's labels)");
  ASSERT_NE(part, std::string::npos);
  const std::string tables = html.substr(part, html.find("<h3>", part + 10) - part);
  int named = 0;
  for (size_t c = 0; c < s.segmented_graphs.size(); ++c)
    for (size_t k = 0; k < s.segmented_graphs[c].mp_names.size(); ++k) {
      const std::string& found = s.segmented_graphs[c].mp_names[k];
      const std::string& matched = s.segmented_matched.at(c).at(k);
      if (matched.empty()) continue;
      // The matched name is the teacher's MP with most samples in common: one of its names.
      const auto& truth = s.demos.mp_names.at(c);
      EXPECT_NE(std::find(truth.begin(), truth.end(), matched), truth.end());
      EXPECT_NE(tables.find(found + " (" + matched + ")"), std::string::npos) << found;
      ++named;
    }
  EXPECT_GE(named, 4);
  EXPECT_EQ(tables.find("_mp0</th>"), std::string::npos);  // no bare generated name left
}

}  // namespace
}  // namespace seqsync::eval
