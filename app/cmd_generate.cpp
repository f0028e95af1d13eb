// seqsync generate OUT_DIR|-o OUT_DIR [--task box|simple|sawing] [--demos N] [--rate HZ] [--noise M] [--seed N]
//                          [--variants [--regrasp-probability P] [--cut-short-probability P]] [--force]
#include "cli_common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync::cli {

namespace {
struct Options {
  OutputFolder out;
  std::string task = "box";
  KinematicTeacherConfig config;
  bool force = false;
  std::uint64_t max_memory = 0;
};
// A kinematic task's demonstration lasts at most about 25 s and has at most 14 columns (the sawing
// task's and the box task's): the estimate takes 30 s and 16.
constexpr double kKinematicDemoSeconds = 30.0, kKinematicColumns = 16.0;
}  // namespace

Runner add_generate(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "generate", "Generate a labelled demonstration set of a thesis task with a kinematic scripted teacher");
  add_output_folder(sub, opt->out, "OUT_DIR", "Folder to write (task.json + demo_01.csv, ...)");
  // Choices and help from the library's task table.
  std::vector<std::string> names;
  std::string help;
  for (const auto& info : kinematic_tasks()) {
    names.push_back(info.name);
    help += (help.empty() ? "" : " | ") + std::string(info.name) + " (" + info.description + ")";
  }
  sub->add_option("--task", opt->task, help)->check(CLI::IsMember(names))->capture_default_str();
  sub->add_option("--demos", opt->config.demonstrations, "Number of demonstrations")->capture_default_str();
  sub->add_option("--rate", opt->config.rate_hz, "Sample rate (Hz)")->capture_default_str();
  sub->add_option("--noise", opt->config.noise, "Gaussian position noise (m)")->capture_default_str();
  sub->add_option("--seed", opt->config.seed, "Seed of the random timing and noise")
      ->check(non_negative_integer())
      ->capture_default_str();
  CLI::Option* variants = sub->add_flag(
      "--variants", opt->config.variants,
      "Box task only: some demonstrations Regrasp between Push and Lift, some recordings end in MoveLeft");
  sub->add_option("--regrasp-probability", opt->config.regrasp_probability,
                  "With --variants: probability of a Regrasp per demonstration")
      ->needs(variants)
      ->capture_default_str();
  sub->add_option("--cut-short-probability", opt->config.cut_short_probability,
                  "With --variants: probability that a demonstration (from the third) ends in MoveLeft")
      ->needs(variants)
      ->capture_default_str();
  sub->add_flag("--force", opt->force, "Replace an existing non-empty output folder");
  add_max_memory_option(sub, opt->max_memory);
  return [opt]() {
    const std::string dir = opt->out.resolve();
    opt->config.task = find_kinematic_task(opt->task)->task;  // a member: checked by the parser
    // Named by its option, as a validator's message would be (check() says the same without it).
    if (opt->config.variants && opt->config.task != KinematicTask::box)
      throw ConfigError("--variants: only the box task has variants, not the " + opt->task + " task");
    if (const std::string s = check(opt->config); !s.empty()) throw ConfigError(s);
    check_memory(
        recording_bytes(opt->config.demonstrations, opt->config.rate_hz, kKinematicDemoSeconds, kKinematicColumns),
        opt->max_memory, "generate", "--demos x --rate x up to 30 s per demonstration", "lower --demos or --rate");
    const DemoSet set = teach_kinematic(opt->config);
    save_demo_set(set, dir, opt->force);
    log("wrote " + counted(static_cast<long long>(set.demos.size()), "demonstration") + " of the " + opt->task +
        " task to " + dir);
  };
}

}  // namespace seqsync::cli
