// seqsync reproduce MODEL.json --scene SCENE [--start FLOW=SECONDS]... [--seed N] [--noise SIGMA] [--fault F]...
//   RUN_DIR|-o RUN_DIR [--json]: exit 3 when the task failed (outputs written all the same).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>

#include "cli_common.hpp"
#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/eval/activation_chart.hpp"
#include "seqsync/eval/reproduce.hpp"
#include "seqsync/eval/results_json.hpp"
#include "seqsync/eval/run_folder.hpp"

namespace seqsync::cli {

namespace {
struct Options {
  std::string model, scene, output;
  OutputFolder out;
  std::vector<std::string> starts, faults;
  std::uint64_t seed = 1;
  double noise = 0.0;
  bool force = false, json = false, allow_task_mismatch = false;
};

// What reproduce prints without --json: the outcome and its counts, from result.json's fields.
std::string summary_text(const nlohmann::json& result, const std::string& dir) {
  std::string out = "outcome      " + result["outcome"].get<std::string>();
  if (!result["reason"].is_null()) out += " (" + result["reason"].get<std::string>() + ")";
  out += " after " + seconds_text(result["time"].get<double>());
  if (!result["detail"].get<std::string>().empty()) out += ": " + result["detail"].get<std::string>();
  std::map<std::string, int> per_flow;
  for (const auto& s : result["switches"]) ++per_flow[s["flow"].get<std::string>()];
  out += "\nswitches     " + std::to_string(result["switches"].size());
  std::string flows;
  for (const auto& [flow, n] : per_flow) flows += (flows.empty() ? "" : ", ") + flow + " " + std::to_string(n);
  if (!flows.empty()) out += " (" + flows + ")";
  const auto& e = result["error_cases"];
  out += "\nerror cases  early " + e["early"].dump() + ", late " + e["late"].dump() + ", wrong successor " +
         e["wrong_successor"].dump() + ", async sync point " + e["async_sync_point"].dump() + ", stuck " +
         e["stuck"].dump() + " (switches against the demonstrations: docs/evaluation.md, \"Error cases\")";
  for (const auto& [flow, at] : result["stalled"].items())
    out += "\nstalled      " + flow + " at " + seconds_text(at["at"].get<double>()) +
           " (waiting at a sync group since " + seconds_text(at["since"].get<double>()) + ")";
  if (result["rejected_steps"].get<long>() > 0) out += "\nrejected     " + result["rejected_steps"].dump() + " steps";
  if (result["sync_group_violations"].get<long>() > 0)
    out += "\nviolations   " + result["sync_group_violations"].dump() +
           " ticks a sync group switched with a member missing";
  out +=
      "\nrun folder   " + dir + " (activations.csv, features.csv, activations.svg, result.json, qpos.csv, scene.txt)\n";
  return out;
}

}  // namespace

Runner add_reproduce(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("reproduce", "Run a model in closed loop with a simulated scene");
  sub->add_option("MODEL", opt->model, "Model file (from seqsync learn)")->required();
  sub->add_option("--scene", opt->scene, scene_option_help())->required();
  sub->add_option("--start", opt->starts, "Delay a flow's start: FLOW=SECONDS")->type_name("FLOW=SECONDS");
  sub->add_option("--seed", opt->seed, "Seed of the sensor noise")
      ->check(non_negative_integer())
      ->capture_default_str();
  sub->add_option("--noise", opt->noise, "Gaussian noise (m) on the position features the executor sees")
      ->capture_default_str();
  sub->add_option("--fault", opt->faults,
                  "Inject a fault (repeatable): block:FLOW:AT:SECONDS (the arm held still), freeze:FEATURE:AT:TICKS, "
                  "drop:FEATURE:AT:TICKS (NaN), nan:AT:TICKS (every feature), delay:FLOW:SECONDS (at most 10), "
                  "knock:AT[:VX,VY,VZ] (docs/evaluation.md)");
  add_output_folder(sub, opt->out, "RUN_DIR", "Run folder to write");
  sub->add_flag("--force", opt->force, "Replace an existing non-empty run folder");
  sub->add_flag("--json", opt->json, "Print result.json instead of the summary");
  sub->add_flag("--allow-task-mismatch", opt->allow_task_mismatch,
                "Run even when the scene's task is not the one the model was learned for");
  return [opt]() {
    opt->output = opt->out.resolve();
    if (!(opt->noise >= 0.0)) throw InputError("--noise", 0, "must be a non-negative number of metres");
    const SkillModel model = load_model(opt->model);
    eval::ReproduceConfig config;
    sim::Simulation simulation(sim::SceneModel::load(opt->scene));
    config.start_offsets = parse_start_offsets(opt->starts, model.task, simulation.scene().spec().time_limit,
                                               "the " + simulation.scene().name() + " scene's time limit");
    config.seed = opt->seed;
    config.noise = opt->noise;
    for (const std::string& f : opt->faults) config.faults.push_back(eval::parse_fault(f, model.task));
    if (const std::string s = check_feature_names(model, simulation.task().features); !s.empty())
      throw InputError(opt->model, 0, "the model does not fit the " + simulation.scene().name() + " scene: " + s);
    if (const std::string s = check_task_name(model, simulation.task().name); !s.empty() && !opt->allow_task_mismatch)
      throw InputError(opt->model, 0, "the " + simulation.scene().name() + " scene: " + s);
    const eval::ReproduceRun run = eval::reproduce(model, simulation, config);
    for (Eigen::Index i = 0; i < run.features.F.cols(); ++i)
      if (const int f = out_of_training_range(model, run.features.F.col(i)); f >= 0) {
        log("warning: at " + seconds_text(run.features.t[i]) + ": " +
            training_range_message(model, f, run.features.F(f, i)));
        break;
      }

    const nlohmann::json result = eval::run_json(model, run);
    write_folder_atomically(opt->output, opt->force, [&](const std::filesystem::path& dir) {
      eval::write_run_files(dir, model, run, simulation.scene(), opt->scene);
    });
    log(std::string("reproduced ") + (run.outcome.success() ? "successfully" : "with failure") + " in " +
        seconds_text(run.outcome.time) + " -> " + opt->output);
    std::cout << (opt->json ? result.dump(2) + "\n" : summary_text(result, opt->output)) << std::flush;
    if (!run.outcome.success())
      throw TaskFailed("reproduce: " + result["reason"].get<std::string>() +
                       (run.outcome.detail.empty() ? "" : " (" + run.outcome.detail + ")") + " after " +
                       seconds_text(run.outcome.time) + "; the run is in " + opt->output);
  };
}

}  // namespace seqsync::cli
