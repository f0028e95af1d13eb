// seqsync segment DEMO_DIR OUT_DIR|-o OUT_DIR [--seed N] [--num-mps FLOW=K]... [cut, HMM and second-pass options]
//                [--json] [--force]
#include <cstdio>
#include <cstdlib>

#include "cli_common.hpp"
#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/segment/segmenter.hpp"

namespace seqsync::cli {

namespace {

struct Options {
  std::string dir, output;
  OutputFolder out;
  std::vector<std::string> num_mps;
  SegmenterConfig config;
  bool force = false, json = false;
};

}  // namespace

Runner add_segment(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CutConfig& cuts = opt->config.cuts;
  GoalHmmConfig& hmm = opt->config.hmm;
  CLI::App* sub = app.add_subcommand(
      "segment", "Label a demonstration set with MPs: cut candidates, HMM assignment, learned goals (goals.json)");
  sub->add_option("DEMO_DIR", opt->dir, "Demonstration-set folder (labels, if any, are ignored)")->required();
  add_output_folder(sub, opt->out, "OUT_DIR", "Folder to write: the same set with label:<flow> columns and goals.json");
  sub->add_option("--seed", hmm.seed, "Seed of the HMM's initialisations")
      ->check(non_negative_integer())
      ->capture_default_str();
  sub->add_option("--num-mps", opt->num_mps, "FLOW=K: fit K MPs for FLOW instead of choosing by BIC (repeatable)")
      ->type_name("FLOW=K");
  sub->add_option("--min-mps", hmm.min_mps, "Smallest number of MPs BIC considers")
      ->check(in_range(1, 100, true))
      ->capture_default_str();
  sub->add_option("--max-mps", hmm.max_mps, "Largest number of MPs BIC considers")
      ->check(in_range(1, 100, true))
      ->capture_default_str();
  sub->add_option("--restarts", hmm.restarts, "Seeded HMM initialisations per number of MPs")
      ->check(in_range(1, 1000, true))
      ->capture_default_str();
  sub->add_option("--smoothing", cuts.smoothing_s, "Half-width of the velocity estimate's window (s)")
      ->check(in_range(0.0, 10.0))
      ->capture_default_str();
  sub->add_option("--rest-fraction", cuts.rest_fraction, "Rest: speed below this fraction of the flow's speed scale")
      ->check(in_range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--peak-fraction", cuts.peak_fraction, "A movement's speed peaks above this fraction of the scale")
      ->check(in_range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--dip-fraction", cuts.dip_fraction, "Speed minima below this fraction of the scale cut movements")
      ->check(in_range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--min-segment", cuts.min_segment_s, "Shortest segment between two cuts (s)")
      ->check(in_range(0.0, 100.0))
      ->capture_default_str();
  sub->add_option("--covariance-floor", hmm.covariance_floor,
                  "SD added to the MPs' goal covariances, as a fraction of the end points' RMS spread")
      ->check(in_range(1e-6, 1.0))
      ->capture_default_str();
  sub->add_option("--orientation-scale", opt->config.orientation_scale,
                  "Goals include orientation (flows with <prefix>.q0..q3 features): metres per radian (0: off)")
      ->check(in_range(0.0, 100.0))
      ->capture_default_str();
  SyncPassConfig& sync = opt->config.sync;
  sub->add_flag("--sync-pass,!--no-sync-pass", sync.enabled,
                "Second pass over all flows: one pair of MP names per coincident switch of two flows (default on)");
  sub->add_flag("--snap", sync.snap, "In the second pass, move recurring coincident switches to one common sample");
  sub->add_option("--sync-window", sync.window_s, "Label changes of two flows at most this far apart coincide (s)")
      ->check(in_range(0.0, 10.0))
      ->capture_default_str();
  sub->add_option("--snap-window", sync.snap_window_s,
                  "Recurring coincident switches at most this far apart move to one sample (s)")
      ->check(in_range(0.0, 10.0))
      ->capture_default_str();
  sub->add_option("--goal-tolerance", sync.goal_tolerance,
                  "Same moment: end points within this fraction of the flow's RMS end-point spread")
      ->check(in_range(0.0, 10.0))
      ->capture_default_str();
  sub->add_flag("--json", opt->json, "Print the report as JSON, with the consistency of the MP names");
  sub->add_flag("--force", opt->force, "Replace an existing non-empty output folder");
  return [opt]() {
    opt->output = opt->out.resolve();
    if (std::string s = check(opt->config); !s.empty()) throw ConfigError(s);
    const DemoSet set = load_demo_set(opt->dir);
    // task.json is copied byte for byte (annotations and formatting kept); read it before the
    // output, which may replace the input folder, is written.
    const std::string task_json = read_file(std::filesystem::path(opt->dir) / "task.json");
    opt->config.num_mps = parse_num_mps(opt->num_mps, set.task);
    const Segmentation seg = segment(set, opt->config);
    const DemoSet labelled = apply_segmentation(set, seg);
    save_demo_set(labelled, opt->output, opt->force);
    // save_demo_set wrote the same content in canonical form.
    write_file_atomically(std::filesystem::path(opt->output) / "task.json", task_json, /*force=*/true);

    if (opt->json) {
      std::fputs(segmentation_report_json(labelled, seg, opt->config).c_str(), stdout);
      log("segmented " + counted(static_cast<long long>(set.demos.size()), "demonstration") + "; wrote " + opt->output);
      return;
    }
    for (const FlowSegmentation& f : seg.flows) {
      int segments = 0, candidates = 0;
      for (size_t m = 0; m < f.labels.size(); ++m) {
        candidates += static_cast<int>(f.candidates[m].size());
        segments += 1;
        for (size_t i = 1; i < f.labels[m].size(); ++i) segments += f.labels[m][i] != f.labels[m][i - 1] ? 1 : 0;
      }
      std::printf("%s: %zu MPs (%s), %d segments (%d before merging); speed scale %.3g/s, rest below %.3g/s\n",
                  f.flow.c_str(), f.mp_names.size(),
                  f.bic.empty() ? "given"
                                : ("BIC over " + std::to_string(opt->config.hmm.min_mps) + ".." +
                                   std::to_string(opt->config.hmm.min_mps + static_cast<int>(f.bic.size()) - 1))
                                      .c_str(),
                  segments, candidates + static_cast<int>(f.labels.size()), f.thresholds.scale, f.thresholds.rest);
      for (size_t k = 0; k < f.mp_names.size(); ++k) {
        std::string goal;
        for (Eigen::Index j = 0; j < f.goals[k].goal.size(); ++j) {
          char v[32];
          std::snprintf(v, sizeof(v), "%s%.4g", j == 0 ? "" : ", ", f.goals[k].goal[j]);
          goal += v;
        }
        std::printf("  %-14s frame %-10s goal [%s]\n", f.mp_names[k].c_str(), f.goals[k].frame.c_str(), goal.c_str());
      }
    }
    if (seg.flows.size() > 1) {
      const Consistency consistency = measure_consistency(labelled, opt->config.sync.window_s);
      std::printf("second pass: %s; %d coincident switches, %d renamed, %d snapped\n",
                  opt->config.sync.enabled ? "on" : "off", seg.sync.coincident, seg.sync.unified, seg.sync.snapped);
      std::printf("consistency:");
      for (const FlowConsistency& f : consistency.flows)
        std::printf(" %s %d distinct MP sequences;", f.flow.c_str(), f.distinct_sequences);
      std::printf(" best coincident switch pair (within %.3g s) in %d of %zu demonstrations\n", consistency.window_s,
                  consistency.best_pair_demos, set.demos.size());
    }
    log("segmented " + counted(static_cast<long long>(set.demos.size()), "demonstration") + "; wrote " + opt->output);
  };
}

}  // namespace seqsync::cli
