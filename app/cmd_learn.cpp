// seqsync learn DEMO_DIR -o MODEL.json [--approach ...] [--classifier ...] [thresholds] [--no-joint-gate]
//               [--no-order-constraints] [--labels seqsync|thesis] [--seed N] [--strict]
// [--force]
#include <chrono>
#include <cstdio>

#include "cli_common.hpp"
#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/learn/classifier_registry.hpp"
#include "seqsync/learn/learner.hpp"

namespace seqsync::cli {

std::string labelling_option_help() {
  return "seqsync: a quiet tail before a switch is labelled switch, and stay samples where another "
         "demonstration switched are dropped (docs/architecture.md) | thesis: neither, every sample before a "
         "switch is stay";
}

namespace {
struct Options {
  std::string dir, output, approach = "sync", classifier = "svm", labelling = "seqsync";
  SyncOptions sync;
  LearnerConfig config;
  bool no_joint_gate = false, no_order_constraints = false, force = false, strict = false;
};
}  // namespace

Runner add_learn(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("learn", "Learn a skill model from a labelled demonstration set");
  sub->add_option("DEMO_DIR", opt->dir, "Demonstration-set folder (task.json + labelled CSVs)")->required();
  sub->add_option("-o,--output", opt->output, "Model file to write (JSON)")->required();
  std::vector<std::string> approaches;
  for (Approach a : all_approaches()) approaches.push_back(to_string(a));
  sub->add_option("--approach", opt->approach, approach_choices(" | "))
      ->check(CLI::IsMember(approaches))
      ->capture_default_str();
  sub->add_option("--classifier", opt->classifier, classifier_help())
      ->check(CLI::IsMember(classifier_names()))
      ->capture_default_str();
  add_sync_options(sub, opt->config.sync, opt->sync);
  sub->add_flag("--no-joint-gate", opt->no_joint_gate,
                "Do not force the members of a sync group to switch on one tick (the thesis's mechanism: identical "
                "training data only; the labelling is still --labels')");
  sub->add_flag("--no-order-constraints", opt->no_order_constraints,
                "Do not store the learned order constraints (thesis 6.4) in the model: no flow waits for another "
                "flow's earlier transition");
  sub->add_option("--stall-after", opt->config.stall_after,
                  "Seconds a flow may wait at a sync group before its status is 'stalled' (0: three times the "
                  "longest wait in the demonstrations, at least 1 s)")
      ->check(in_range(0.0, 3600.0))
      ->capture_default_str();
  sub->add_option("--labels", opt->labelling, labelling_option_help())
      ->check(CLI::IsMember({"seqsync", "thesis"}))
      ->capture_default_str();
  sub->add_option("--seed", opt->config.seed, "Seed of the cross-validation folds")
      ->check(non_negative_integer())
      ->capture_default_str();
  sub->add_option("--threads", opt->config.threads, "Classifiers trained in parallel (0: all cores)")
      ->transform(thread_count())
      ->capture_default_str();
  sub->add_flag("--force", opt->force, "Overwrite an existing model file");
  sub->add_flag("--strict", opt->strict,
                "Refuse probable label typos (an MP shorter than " + std::to_string(kMinMpSamples) +
                    " samples in every run, or in one demonstration only) instead of warning");
  return [opt]() {
    parse_approach(opt->approach, opt->config.approach);
    parse_classifier_type(opt->classifier, opt->config.classifier.type);
    opt->config.joint_gate = !opt->no_joint_gate;
    opt->config.order_constraints = !opt->no_order_constraints;
    if (opt->labelling == "thesis") opt->config.quiet_tolerance = 0.0;
    apply_sync_options(opt->config.sync, opt->sync);
    // Refuse an output that cannot be written before spending time learning.
    if (std::filesystem::is_directory(opt->output))
      throw InputError(opt->output, 0, "output is a folder, expected a model file name");
    if (std::filesystem::exists(opt->output) && !opt->force)
      throw InputError(opt->output, 0, "output exists; use --force to overwrite it");
    const auto start = std::chrono::steady_clock::now();
    const DemoSet set = load_demo_set(opt->dir, opt->config.threads);
    const std::vector<LabelWarning> warnings = suspicious_labels(set);
    for (const LabelWarning& w : warnings) {
      const std::string file = (std::filesystem::path(opt->dir) / w.file).string();
      const std::string what = "flow " + w.flow + ": MP " + quoted_value(w.mp) + " " + w.problem + ": a label typo?";
      if (opt->strict) throw InputError(file, w.line, what + " (--strict)");
      log("warning: " + file + ":" + std::to_string(w.line) + ": " + what);
    }
    const SkillModel model = learn(set, opt->config, opt->dir);
    write_file_atomically(opt->output, model_to_json(model), opt->force);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    int classifiers = 0;
    auto trained = [](const TransitionClassifier& c) { return is_trained(c.kind) ? 1 : 0; };
    for (const auto& f : model.flows)
      for (const auto& n : f.nodes) classifiers += trained(n.classifier);
    for (const auto& h : model.combinations) classifiers += trained(h.classifier);
    for (const auto& p : model.phases) {
      classifiers += trained(p.classifier);
      for (const auto& f : p.flows)
        for (const auto& m : f.mps) classifiers += trained(m.classifier);
    }
    log("learned " + counted(classifiers, "classifier") + ", " +
        counted(static_cast<long long>(model.sync_groups.size()), "sync group") + ", " +
        counted(static_cast<long long>(model.order_constraints.size()), "order constraint") + " from " +
        counted(static_cast<long long>(set.demos.size()), "demonstration") + " (" + to_string(model.approach) + ", " +
        to_string(model.classifier.type) + ") in " + seconds_text(seconds) + " -> " + opt->output);
  };
}

}  // namespace seqsync::cli
