// seqsync demo [OUT_DIR|-o OUT_DIR] [--scene S]... [--trials N] [--demos K] [--teacher T] [--seed S] [--force]: the
// main job (eval/demo.hpp). On the box, simple, tray and handover scenes (or those given): teach, segment, find
// synchronisation points, learn every approach, reproduce, evaluate, and write one self-contained
// HTML report.
#include <iostream>

#include "cli_common.hpp"
#include "seqsync/eval/demo.hpp"
#include "seqsync/eval/evaluate.hpp"
#include "seqsync/eval/results_json.hpp"

namespace seqsync::cli {

// cmd_eval.cpp: eval's table of one result (with the legend of its columns unless !legend), and
// that legend alone.
std::string eval_table(const eval::EvalResult& r, bool legend = true);
std::string eval_table_legend();

namespace {
struct Options {
  std::string output = "seqsync-demo";
  OutputFolder out;
  bool json = false;
  eval::DemoConfig config;
  std::string teacher = sim::to_string(eval::DemoConfig{}.teacher);
  bool force = false;
  std::uint64_t max_memory = 0;
};
}  // namespace

Runner add_demo(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("demo",
                                     "The whole pipeline on the box, simple, tray and handover scenes (or others), "
                                     "with an HTML report (the main job)");
  add_output_folder(sub, opt->out, "OUT_DIR",
                    "Folder to write (demonstrations, models, report.html; seqsync-demo unless given)",
                    /*required=*/false);
  sub->add_option("--scene", opt->config.scenes, "Scenes to run, in order: " + scene_option_help())
      ->capture_default_str();
  sub->add_option("--trials", opt->config.trials, "Evaluation trials per scene")
      ->check(in_range(1, 10000, true))
      ->capture_default_str();
  sub->add_option("--demos", opt->config.demos, "Demonstrations per set")
      ->check(in_range(2, 1000, true))
      ->capture_default_str();
  sub->add_option("--teacher", opt->teacher, teacher_option_help())
      ->check(CLI::IsMember({"scripted", "human"}))
      ->capture_default_str();
  sub->add_option("--threads", opt->config.threads, "Trials in parallel (0: all cores)")
      ->transform(thread_count())
      ->capture_default_str();
  sub->add_option("--seed", opt->config.seed, "Seed of everything")
      ->check(non_negative_integer())
      ->capture_default_str();
  sub->add_flag("--force", opt->force, "Replace an existing non-empty output folder");
  sub->add_flag("--json", opt->json, "Print one JSON object: the report's path and each scene's eval results");
  add_max_memory_option(sub, opt->max_memory);
  return [opt]() {
    opt->output = opt->out.resolve(opt->output);
    sim::parse_teacher_kind(opt->teacher, opt->config.teacher);
    for (const std::string& scene : opt->config.scenes)
      check_memory(eval::eval_bytes(eval::scene_eval_config(opt->config, scene)), opt->max_memory,
                   "demo (" + scene + " scene)", "--demos per trial x the trials running at once (--threads)",
                   "lower --demos or --threads");
    opt->config.log = [](const std::string& line) { log(line); };
    const eval::DemoResult result = eval::run_demo(opt->config, opt->output, opt->force);
    if (opt->json) {
      nlohmann::json scenes = nlohmann::json::array();
      for (const auto& s : result.scenes) scenes.push_back(eval::eval_json(s.eval));
      std::cout << nlohmann::json{{"report", result.report.string()}, {"scenes", scenes}}.dump(2) << "\n";
      return;
    }
    for (const auto& s : result.scenes) {
      std::cout << "\n"
                << s.scene << " scene, " << counted(s.eval.config.trials, "trial") << ":\n"
                << eval_table(s.eval, /*legend=*/false);
    }
    std::cout << "\n" << eval_table_legend() << "\nreport: " << result.report.string() << "\n";
  };
}

}  // namespace seqsync::cli
