// seqsync generate OUT_DIR [--task box|simple] [--demos N] [--rate HZ] [--noise M] [--seed N] [--force]
#include "cli_common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync::cli {

namespace {
struct Options {
  std::string dir, task = "box";
  KinematicTeacherConfig config;
  bool force = false;
};
}  // namespace

Runner add_generate(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "generate", "Generate a labelled demonstration set of a thesis task with a kinematic scripted teacher");
  sub->add_option("-o,--output,OUT_DIR", opt->dir, "Folder to write (task.json + CSVs)")->required();
  sub->add_option("--task", opt->task, "box (box picking, thesis 5.2) | simple (ROBOTIS-OP2 task, thesis 5.1)")
      ->check(CLI::IsMember({"box", "simple"}))
      ->capture_default_str();
  sub->add_option("--demos", opt->config.demonstrations, "Number of demonstrations")->capture_default_str();
  sub->add_option("--rate", opt->config.rate_hz, "Sample rate (Hz)")->capture_default_str();
  sub->add_option("--noise", opt->config.noise, "Gaussian position noise (m)")->capture_default_str();
  sub->add_option("--seed", opt->config.seed, "Seed of the random timing and noise")
      ->check(non_negative_integer())
      ->capture_default_str();
  sub->add_flag("--force", opt->force, "Replace an existing non-empty output folder");
  return [opt]() {
    opt->config.task = opt->task == "box" ? KinematicTask::box : KinematicTask::simple;
    if (const std::string s = check(opt->config); !s.empty()) throw InputError("", 0, s);
    const DemoSet set = teach_kinematic(opt->config);
    save_demo_set(set, opt->dir, opt->force);
    log("wrote " + std::to_string(set.demos.size()) + " demonstrations of the " + opt->task + " task to " + opt->dir);
  };
}

}  // namespace seqsync::cli
