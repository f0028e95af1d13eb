// seqsync teach box|simple -o DIR [--demos N] [--seed S] [--rate HZ] [--force]
// Records labelled demonstrations with the MuJoCo scenes' scripted teachers (thesis 4.2.1, 5.1, 5.2).
#include <cstdio>

#include "cli_common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/sim/teacher.hpp"

namespace seqsync::cli {

namespace {
struct Options {
  std::string scene, dir;
  sim::TeacherConfig config;
  bool force = false;
};
}  // namespace

Runner add_teach(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "teach", "Record labelled demonstrations in MuJoCo with a scripted teacher (box picking or the simple task)");
  sub->add_option("SCENE", opt->scene, "box (two-arm box picking, thesis 5.2) | simple (ROBOTIS-OP2 task, thesis 5.1)")
      ->required()
      ->check(CLI::IsMember({"box", "simple"}));
  sub->add_option("-o,--output", opt->dir, "Folder to write (task.json + demo_000.csv, ...)")->required();
  sub->add_option("--demos", opt->config.demonstrations, "Number of demonstrations")->capture_default_str();
  sub->add_option("--seed", opt->config.seed, "Seed of the random delays, jitter and scatter")->capture_default_str();
  sub->add_option("--rate", opt->config.control_rate_hz, "Control and recording rate (Hz)")->capture_default_str();
  sub->add_flag("--force", opt->force, "Replace an existing non-empty output folder");
  return [opt]() {
    sim::parse_scene_kind(opt->scene, opt->config.scene);
    if (const std::string s = sim::check(opt->config); !s.empty()) throw InputError("", 0, s);
    const sim::TeacherRun run = sim::teach(opt->config);
    double seconds = 0.0;
    for (size_t m = 0; m < run.outcomes.size(); ++m) {
      const sim::Outcome& o = run.outcomes[m];
      // A teacher that fails its own task would teach the failure: write nothing.
      if (!o.success())
        throw std::runtime_error("demonstration " + run.set.demos[m].name + " failed: " + sim::to_string(o.reason) +
                                 " at " + std::to_string(o.time) + " s (" + o.detail + "); nothing written");
      seconds += run.set.demos[m].t[run.set.demos[m].num_samples() - 1];
    }
    save_demo_set(run.set, opt->dir, opt->force);
    char mean[32];
    std::snprintf(mean, sizeof(mean), "%.1f", seconds / static_cast<double>(run.outcomes.size()));
    log("wrote " + std::to_string(run.set.demos.size()) + " demonstrations of the " + opt->scene + " scene to " +
        opt->dir + " (all succeeded, " + mean + " s each on average)");
  };
}

}  // namespace seqsync::cli
