// seqsync reproduce MODEL.json --scene box|simple [--start FLOW=SECONDS]... [--seed N] [--noise SIGMA] -o RUN_DIR
#include <fstream>
#include <iostream>

#include "cli_common.hpp"
#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/eval/activation_chart.hpp"
#include "seqsync/eval/reproduce.hpp"
#include "seqsync/eval/results_json.hpp"

namespace seqsync::cli {

namespace {
struct Options {
  std::string model, scene, output;
  std::vector<std::string> starts, faults;
  std::uint64_t seed = 1;
  double noise = 0.0;
  bool force = false;
};

}  // namespace

std::vector<eval::ActivationRow> activation_rows(const SkillModel& model, const eval::ReproduceRun& run) {
  std::vector<eval::ActivationRow> rows;
  for (size_t c = 0; c < model.flows.size(); ++c) {
    eval::ActivationRow row;
    row.flow = model.flows[c].name;
    for (const auto& n : model.flows[c].nodes) row.mps.push_back(n.mp);
    row.nodes = run.nodes[c];
    rows.push_back(std::move(row));
  }
  return rows;
}

Runner add_reproduce(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("reproduce", "Run a model in closed loop with a simulated scene");
  sub->add_option("MODEL", opt->model, "Model file (from seqsync learn)")->required();
  sub->add_option("--scene", opt->scene, scene_option_help())->required();
  sub->add_option("--start", opt->starts, "Delay a flow's start: FLOW=SECONDS");
  sub->add_option("--seed", opt->seed, "Seed of the sensor noise")
      ->check(non_negative_integer())
      ->capture_default_str();
  sub->add_option("--noise", opt->noise, "Gaussian noise (m) on the position features the executor sees")
      ->capture_default_str();
  sub->add_option("--fault", opt->faults,
                  "Inject a fault (repeatable): block:FLOW:AT:SECONDS (the arm held still), freeze:FEATURE:AT:TICKS, "
                  "drop:FEATURE:AT:TICKS (NaN), nan:AT:TICKS (every feature), delay:FLOW:SECONDS (at most 10), "
                  "knock:AT[:VX,VY,VZ] (docs/evaluation.md)");
  sub->add_option("-o,--output", opt->output, "Run folder to write")->required();
  sub->add_flag("--force", opt->force, "Replace an existing non-empty run folder");
  return [opt]() {
    if (!(opt->noise >= 0.0)) throw InputError("--noise", 0, "must be a non-negative number of metres");
    const SkillModel model = load_model(opt->model);
    eval::ReproduceConfig config;
    config.start_offsets = parse_start_offsets(opt->starts, model.task);
    config.seed = opt->seed;
    config.noise = opt->noise;
    for (const std::string& f : opt->faults) config.faults.push_back(eval::parse_fault(f, model.task));
    sim::Simulation simulation(sim::SceneModel::load(opt->scene));
    if (const std::string s = check_feature_names(model, simulation.task().features); !s.empty())
      throw InputError(opt->model, 0, "the model does not fit the " + simulation.scene().name() + " scene: " + s);
    const eval::ReproduceRun run = eval::reproduce(model, simulation, config);

    const nlohmann::json result = eval::run_json(model, run);
    write_folder_atomically(opt->output, opt->force, [&](const std::filesystem::path& dir) {
      std::string csv = "t";
      for (const auto& f : model.flows) csv += "," + f.name;
      csv += "\n";
      for (size_t i = 0; i < run.t.size(); ++i) {
        csv += std::to_string(run.t[i]);
        for (size_t c = 0; c < model.flows.size(); ++c) {
          csv += ",";
          if (run.nodes[c][i] >= 0) csv += model.flows[c].nodes[run.nodes[c][i]].mp;
        }
        csv += "\n";
      }
      write_text(dir / "activations.csv", csv);
      DemoSet recorded;
      recorded.task = model.task;
      recorded.mp_names = model.mp_names();
      write_text(dir / "features.csv", demo_to_csv(recorded, run.features));
      write_text(dir / "activations.svg",
                 eval::activation_svg(run.t, activation_rows(model, run),
                                      std::string(to_string(model.approach)) + " on " + simulation.scene().name()));
      write_text(dir / "result.json", result.dump(2) + "\n");
    });
    log(std::string("reproduced ") + (run.outcome.success() ? "successfully" : "with failure") + " in " +
        std::to_string(run.outcome.time) + " s -> " + opt->output);
    std::cout << result.dump(2) << "\n";
  };
}

}  // namespace seqsync::cli
