// seqsync sync-points DEMO_DIR [--mean-threshold S] [--var-threshold S2] [--json]
#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "seqsync/sync/sync_points.hpp"

namespace seqsync::cli {

namespace {

struct Options {
  std::string dir;
  SyncConfig sync;
  bool json = false;
};

// The thesis's tables 5.1/5.2 for one pair of flows; '*' marks SPs.
void print_tables(const std::vector<SequenceGraph>& graphs, const SyncAnalysis& an, int fa, int fb) {
  const SyncMatrix m = sync_matrix(an, fa, fb);
  if (m.rows.empty()) return;
  for (int which = 0; which < 2; ++which) {
    std::printf("\n%s (rows: %s enters, columns: %s enters)\n", which == 0 ? "mean of t_a - t_b in s" : "variance in s^2",
                graphs[fa].flow_name.c_str(), graphs[fb].flow_name.c_str());
    std::printf("%-16s", "");
    for (const auto& c : m.cols) std::printf(" %14s", entered_label(graphs[fb], c).c_str());
    std::printf("\n");
    for (size_t r = 0; r < m.rows.size(); ++r) {
      std::printf("%-16s", entered_label(graphs[fa], m.rows[r]).c_str());
      for (size_t c = 0; c < m.cols.size(); ++c) {
        const TransitionPair* p = m.cell(r, c);
        char cell[32];
        if (p == nullptr) std::snprintf(cell, sizeof(cell), "-");
        else std::snprintf(cell, sizeof(cell), "%.3f%s", which == 0 ? p->mean : p->variance, p->sync ? "*" : " ");
        std::printf(" %14s", cell);
      }
      std::printf("\n");
    }
  }
}

}  // namespace

Runner add_sync_points(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("sync-points", "Find the synchronisation points of a labelled demonstration set");
  sub->add_option("DEMO_DIR", opt->dir, "Demonstration-set folder (task.json + labelled CSVs)")->required();
  sub->add_option("--mean-threshold", opt->sync.mean_threshold, "Accept pairs with |mean| below this (s)")
      ->check(positive_number())
      ->capture_default_str();
  sub->add_option("--var-threshold", opt->sync.var_threshold, "Accept pairs with variance below this (s^2)")
      ->check(positive_number())
      ->capture_default_str();
  sub->add_flag("--json", opt->json, "Print one JSON object instead of tables");
  return [opt]() {
    const DemoSet set = load_demo_set(opt->dir);
    require_labelled(set, opt->dir, 2);
    const auto graphs = build_sequence_graphs(set);
    const SyncAnalysis an = find_sync_points(graphs, static_cast<int>(set.demos.size()), opt->sync, opt->dir);
    const auto& names = set.mp_names;
    if (opt->json) {
      nlohmann::json j;
      j["flows"] = nlohmann::json::array();
      for (const auto& f : set.task.flows) j["flows"].push_back(f.name);
      j["demonstrations"] = an.demonstrations;
      j["thresholds"] = {{"mean", an.config.mean_threshold}, {"variance", an.config.var_threshold}};
      j["pairs"] = nlohmann::json::array();
      for (const auto& p : an.pairs) {
        j["pairs"].push_back({{"a", transition_json(set.task, names, p.a)},
                              {"b", transition_json(set.task, names, p.b)},
                              {"mean", p.mean},
                              {"variance", p.variance},
                              {"sync", p.sync}});
      }
      j["sync_points"] = nlohmann::json::array();
      for (const auto& [a, b] : an.sync_points)
        j["sync_points"].push_back({{"a", transition_json(set.task, names, a)}, {"b", transition_json(set.task, names, b)}});
      j["groups"] = nlohmann::json::array();
      for (const auto& g : an.groups) {
        nlohmann::json members = nlohmann::json::array();
        for (const auto& id : g) members.push_back(transition_json(set.task, names, id));
        j["groups"].push_back(members);
      }
      j["skipped"] = nlohmann::json::array();
      for (const auto& s : an.skipped) {
        j["skipped"].push_back({{"transition", transition_json(set.task, names, s.transition)},
                                {"occurs_in", s.occurs_in},
                                {"reason", s.reason}});
      }
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::printf("%d demonstrations; thresholds: |mean| < %g s, variance < %g s^2; * = synchronisation point\n",
                an.demonstrations, an.config.mean_threshold, an.config.var_threshold);
    for (size_t a = 0; a < graphs.size(); ++a)
      for (size_t b = a + 1; b < graphs.size(); ++b) print_tables(graphs, an, static_cast<int>(a), static_cast<int>(b));
    std::printf("\nsynchronisation points:\n");
    if (an.sync_points.empty()) std::printf("  (none)\n");
    for (const auto& [a, b] : an.sync_points)
      std::printf("  %s  <->  %s\n", graphs[a.flow].describe(a).c_str(), graphs[b.flow].describe(b).c_str());
    std::printf("sync groups:\n");
    if (an.groups.empty()) std::printf("  (none)\n");
    for (size_t g = 0; g < an.groups.size(); ++g) {
      std::printf("  %zu:", g);
      for (const auto& id : an.groups[g]) std::printf("  [%s]", graphs[id.flow].describe(id).c_str());
      std::printf("\n");
    }
    if (!an.skipped.empty()) {
      std::printf("skipped:\n");
      for (const auto& s : an.skipped)
        std::printf("  %s: %s\n", graphs[s.transition.flow].describe(s.transition).c_str(), s.reason.c_str());
    }
  };
}

}  // namespace seqsync::cli
