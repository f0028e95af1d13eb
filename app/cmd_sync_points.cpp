// seqsync sync-points DEMO_DIR [--mean-threshold S] [--var-threshold S2] [--min-support F]
//                    [--thresholds fixed|auto] [--json]
#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "seqsync/sync/sync_json.hpp"
#include "seqsync/sync/sync_points.hpp"

namespace seqsync::cli {

namespace {

struct Options {
  std::string dir;
  SyncConfig sync;
  SyncOptions sync_options;
  bool json = false;
};

// The thesis's tables 5.1/5.2 for one pair of flows; '*' marks SPs.
void print_tables(const std::vector<SequenceGraph>& graphs, const SyncAnalysis& an, int fa, int fb) {
  const SyncMatrix m = sync_matrix(an, fa, fb);
  if (m.rows.empty()) return;
  const char* titles[] = {"mean of t_a - t_b in s", "variance in s^2", "support (fraction of demonstrations matched)"};
  for (int which = 0; which < 3; ++which) {
    std::printf("\n%s (rows: %s enters, columns: %s enters)\n", titles[which], graphs[fa].flow_name.c_str(),
                graphs[fb].flow_name.c_str());
    std::printf("%-16s", "");
    for (const auto& c : m.cols) std::printf(" %14s", entered_label(graphs[fb], c).c_str());
    std::printf("\n");
    for (size_t r = 0; r < m.rows.size(); ++r) {
      std::printf("%-16s", entered_label(graphs[fa], m.rows[r]).c_str());
      for (size_t c = 0; c < m.cols.size(); ++c) {
        const TransitionPair* p = m.cell(r, c);
        char cell[32];
        if (p == nullptr)
          std::snprintf(cell, sizeof(cell), "-");
        else
          std::snprintf(cell, sizeof(cell), "%.3f%s",
                        which == 0   ? p->mean
                        : which == 1 ? p->variance
                                     : p->support,
                        p->sync ? "*" : " ");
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
  add_sync_options(sub, opt->sync, opt->sync_options);
  sub->add_flag("--json", opt->json, "Print one JSON object instead of tables");
  return [opt]() {
    apply_sync_options(opt->sync, opt->sync_options);
    const DemoSet set = load_demo_set(opt->dir);
    require_labelled(set, opt->dir, 2);
    const auto graphs = build_sequence_graphs(set);
    const SyncAnalysis an = find_sync_points(graphs, static_cast<int>(set.demos.size()), opt->sync, opt->dir);
    if (opt->json) {
      std::vector<std::string> demo_names;
      for (const auto& d : set.demos) demo_names.push_back(d.name);
      std::cout << sync_analysis_json(set.task, graphs, an, demo_names).dump(2) << "\n";
      return;
    }
    std::printf("%d demonstrations; thresholds: |mean| < %g s, variance < %g s^2; * = synchronisation point\n",
                an.demonstrations, an.config.mean_threshold, an.config.var_threshold);
    std::printf("thresholds %s", to_string(an.config.method));
    if (an.config.method == ThresholdMethod::auto_) std::printf(" (from the tempo: median MP duration %g s)", an.tempo);
    std::printf("; support >= %g of the demonstrations, and two\n", an.config.min_support);
    for (size_t a = 0; a < graphs.size(); ++a)
      for (size_t b = a + 1; b < graphs.size(); ++b) print_tables(graphs, an, static_cast<int>(a), static_cast<int>(b));
    std::printf("\nsynchronisation points:\n");
    if (an.sync_points.empty()) std::printf("  (none)\n");
    for (const auto& [a, b] : an.sync_points) {
      const TransitionPair* p = an.find(a, b);
      std::printf("  %s  <->  %s  (support %.2f, %zu matched switches)\n", graphs[a.flow].describe(a).c_str(),
                  graphs[b.flow].describe(b).c_str(), p->support, p->occurrences.size());
    }
    std::printf("sync groups:\n");
    if (an.groups.empty()) std::printf("  (none)\n");
    for (size_t g = 0; g < an.groups.size(); ++g) {
      std::printf("  %zu:", g);
      for (const auto& id : an.groups[g]) std::printf("  [%s]", graphs[id.flow].describe(id).c_str());
      std::printf("\n");
    }
    std::printf("order constraints (min lag %g s):\n", an.config.order_min_lag);
    if (an.order_constraints.empty()) std::printf("  (none)\n");
    for (const auto& oc : an.order_constraints)
      std::printf("  %s  before  %s  (min lag %.2f s, support %.2f)\n",
                  graphs[oc.before.flow].describe(oc.before).c_str(), graphs[oc.after.flow].describe(oc.after).c_str(),
                  oc.min_lag, oc.support);
    if (!an.skipped.empty()) {
      std::printf("skipped:\n");
      for (const auto& s : an.skipped)
        std::printf("  %s: %s\n", graphs[s.transition.flow].describe(s.transition).c_str(), s.reason.c_str());
    }
  };
}

}  // namespace seqsync::cli
