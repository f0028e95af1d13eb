// seqsync segment-score OUT_DIR REFERENCE_DIR [--tolerance S] [--rest-label NAME] [--json]
//                       [-o NAMED_DIR [--force]]: NAMED_DIR is OUT_DIR with its MPs named after the reference's
#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/segment/score.hpp"

namespace seqsync::cli {

namespace {
struct Options {
  std::string dir, reference, output;
  ScoreConfig config;
  bool json = false, force = false;
};
}  // namespace

Runner add_segment_score(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "segment-score", "Compare a segmented set's labels with a reference labelling of the same demonstrations");
  sub->add_option("OUT_DIR", opt->dir, "Labelled demonstration set to score (e.g. seqsync segment's output)")
      ->required();
  sub->add_option("REFERENCE_DIR", opt->reference,
                  "Reference labelling of the same demonstrations (paired by file name)")
      ->required();
  sub->add_option("--tolerance", opt->config.tolerance, "Boundaries this close match (s)")
      ->check(in_range(0.0, 1e6))
      ->capture_default_str();
  sub->add_option("--rest-label", opt->config.rest_label,
                  "Score against the reference with this label's samples joined to the MP before them (the core "
                  "label rule), e.g. 'rest' of an imported human segmentation");
  sub->add_flag("--json", opt->json, "Print one JSON object");
  sub->add_option("-o,--output", opt->output,
                  "Also write OUT_DIR's set with every matched MP renamed after its reference MP (goals too)");
  sub->add_flag("--force", opt->force, "Replace an existing non-empty output folder");
  return [opt]() {
    if (std::string s = check(opt->config); !s.empty()) throw ConfigError("--tolerance: " + s);
    const DemoSet found = load_demo_set(opt->dir);
    const DemoSet reference = load_demo_set(opt->reference);
    const SegmentationScore score = score_segmentation(found, reference, opt->config, opt->dir, opt->reference);
    if (!opt->output.empty()) {
      save_demo_set(named_after(found, reference, score), opt->output, opt->force);
      log("wrote " + opt->dir + "'s set with its MPs named after " + opt->reference + "'s to " + opt->output);
    }
    if (opt->json) {
      nlohmann::json flows = nlohmann::json::object();
      for (size_t c = 0; c < score.flows.size(); ++c) {
        const FlowScore& f = score.flows[c];
        nlohmann::json matching = nlohmann::json::object();  // found MP -> reference MP, null when unmatched
        for (size_t k = 0; k < f.match.size(); ++k) {
          const std::string name = matched_name(reference, f, static_cast<int>(k));
          matching[found.mp_names[c][k]] = name.empty() ? nlohmann::json() : nlohmann::json(name);
        }
        flows[f.flow] = {
            {"accuracy", f.accuracy},
            {"timing", {{"mean", f.timing.mean}, {"median", f.timing.median}, {"max", f.timing.max}}},
            {"precision", f.precision},
            {"recall", f.recall},
            {"f1", f.f1},
            {"boundaries",
             {{"found", f.found_boundaries}, {"reference", f.reference_boundaries}, {"matched", f.matched_boundaries}}},
            {"matching", matching}};
      }
      std::cout << nlohmann::json{{"tolerance", score.tolerance}, {"flows", flows}}.dump(2) << "\n";
      return;
    }
    std::printf("%zu demonstrations; boundary tolerance %g s%s\n", found.demos.size(), score.tolerance,
                opt->config.rest_label.empty()
                    ? ""
                    : ("; reference '" + opt->config.rest_label + "' joined to the MP before").c_str());
    for (size_t c = 0; c < score.flows.size(); ++c) {
      const FlowScore& f = score.flows[c];
      std::printf("%s: accuracy %.2f%%\n", f.flow.c_str(), 100.0 * f.accuracy);
      std::printf("  transition timing (%d reference transitions): mean %.4f s, median %.4f s, max %.4f s\n",
                  f.timing.count, f.timing.mean, f.timing.median, f.timing.max);
      std::printf("  boundaries: precision %.3f, recall %.3f, F1 %.3f (%d found, %d reference, %d matched)\n",
                  f.precision, f.recall, f.f1, f.found_boundaries, f.reference_boundaries, f.matched_boundaries);
      for (size_t k = 0; k < f.match.size(); ++k) {
        const std::string name = matched_name(reference, f, static_cast<int>(k));
        std::printf("  %s -> %s\n", found.mp_names[c][k].c_str(), name.empty() ? "(unmatched)" : name.c_str());
      }
    }
  };
}

}  // namespace seqsync::cli
