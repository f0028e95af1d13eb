// seqsync eval --scene SCENE --trials N [--approaches LIST] [--labels truth|segmented]
//              [--teacher scripted|human] [--labelling seqsync|thesis] [--demos K]
//              [--classifier NAME] [--threads T] [--seed S] [--json] [-o DIR [--keep-runs]] [--force]
// seqsync eval --rerun DIR --trial K [--approaches LIST] -o RUN_DIR [--force]: one trial of an
//              evaluation written with -o, run again exactly (its model and run folder per approach)
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>

#include "cli_common.hpp"
#include "distributed.hpp"
#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/interrupt.hpp"
#include "seqsync/eval/evaluate.hpp"
#include "seqsync/eval/result_columns.hpp"
#include "seqsync/eval/results_json.hpp"
#include "seqsync/eval/run_folder.hpp"
#include "seqsync/eval/trial_runs.hpp"
#include "seqsync/learn/classifier_registry.hpp"
#include "seqsync/sim/scene.hpp"

namespace seqsync::cli {

namespace {
// "a,b,c": the form --approaches takes.
std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ",") + n;
  return out;
}

struct Options {
  std::string scene = "box", approaches = joined(eval::EvalConfig{}.approaches), labels = "truth", output;
  std::string classifier = "svm", teacher = "scripted", labelling = "seqsync";
  eval::EvalConfig config;
  bool json = false, force = false, keep_runs = false;
  std::string rerun;  // --rerun DIR: the folder of an earlier eval -o
  int trial = -1;     // --trial K
  std::uint64_t max_memory = 0;
  double require_success = -1.0;  // --require-success RATE; < 0: not given
};

// trials.csv: a row per trial and approach, the start offsets (one column start.<flow> per flow,
// seconds) last, so the trial can be re-run and looked at (docs/formats.md).
std::string trials_csv(const eval::EvalResult& result, const std::vector<std::string>& flows) {
  std::ostringstream csv;
  csv << "trial,approach,outcome,reason,time,early,late,wrong_successor,async_sync_point,stuck";
  for (const auto& f : flows) csv << ",start." << f;
  csv << ",seed\n";
  for (const auto& r : result.runs) {
    csv << r.trial << "," << r.approach << "," << (r.success ? "success" : "failure") << "," << r.reason << ","
        << number_text(r.time) << "," << r.error_cases.early << "," << r.error_cases.late << ","
        << r.error_cases.wrong_successor << "," << r.error_cases.async_sync_point << "," << r.error_cases.stuck;
    for (size_t c = 0; c < flows.size(); ++c)  // shortest text that reads back as the same offset
      csv << "," << number_text(c < r.start_offsets.size() ? r.start_offsets[c] : 0.0);
    csv << "," << eval::trial_seed(result.config.seed, r.trial) << "\n";
  }
  return csv.str();
}

// runs/trial_0007: zero-padded so the folders list in trial order.
std::string trial_folder(int trial) {
  char name[32];
  std::snprintf(name, sizeof(name), "trial_%04d", trial);
  return name;
}

// The scene's flows, in task order (trials.csv's start.FLOW columns).
std::vector<std::string> scene_flows(const std::string& scene_name) {
  std::vector<std::string> flows;
  const auto scene = sim::SceneModel::load(scene_name);  // kept alive: the loop reads its spec
  for (const auto& arm : scene->spec().arms) flows.push_back(arm.flow);
  return flows;
}

// eval --rerun DIR --trial K -o RUN_DIR: the trial's every (or every chosen) approach again, from
// DIR/config.json, into RUN_DIR/APPROACH/ (model.json and the run files); each outcome is compared
// with DIR/trials.csv's row, which a rerun must reproduce exactly.
void rerun_trial(const Options& opt, bool approaches_given) {
  const std::filesystem::path dir = opt.rerun;
  if (opt.trial < 0) throw ConfigError("--rerun: needs --trial K (a trial of " + opt.rerun + "/trials.csv)");
  if (opt.output.empty()) throw ConfigError("--rerun: needs -o RUN_DIR for the trial's models and runs");
  const std::string config_file = (dir / "config.json").string();
  eval::EvalConfig config = eval::eval_config_from_json(read_file(config_file), config_file);
  std::vector<std::string> approaches = config.approaches;
  if (approaches_given) {
    approaches = split_list(opt.approaches);
    for (const auto& a : approaches)
      if (std::find(config.approaches.begin(), config.approaches.end(), a) == config.approaches.end())
        throw ConfigError("--approaches: " + opt.rerun + " did not evaluate '" + a + "' (it has " +
                          joined(config.approaches) + ")");
  }
  if (opt.trial >= config.trials)
    throw ConfigError("--trial: " + opt.rerun + " has trials 0 to " + std::to_string(config.trials - 1) + ", not " +
                      std::to_string(opt.trial));
  // The recorded outcome of each approach in this trial: "outcome,reason,time".
  std::map<std::string, std::string> recorded;
  const std::string csv_file = (dir / "trials.csv").string();
  std::istringstream csv(read_file(csv_file));
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells.size() >= 5 && cells[0] == std::to_string(opt.trial))
      recorded[cells[1]] = cells[2] + "," + cells[3] + "," + cells[4];
  }
  nlohmann::json runs = nlohmann::json::object();  // --json: per approach its result.json and the check
  write_folder_atomically(opt.output, opt.force, [&](const std::filesystem::path& out) {
    sim::Simulation simulation(sim::SceneModel::load(config.scene));
    for (const std::string& approach : approaches) {
      SkillModel model;
      const eval::ReproduceRun run = eval::rerun_trial(config, opt.trial, approach, simulation, {}, &model);
      const std::filesystem::path run_dir = out / approach;
      std::filesystem::create_directories(run_dir);
      write_text(run_dir / "model.json", model_to_json(model));
      eval::write_run_files(run_dir, model, run, simulation.scene(), config.scene);
      const std::string now = std::string(run.outcome.success() ? "success" : "failure") + "," +
                              eval::failure_reason(run) + "," + number_text(run.outcome.time);
      const auto it = recorded.find(approach);
      const std::string check = it == recorded.end() ? " (not in " + csv_file + ")"
                                : it->second == now  ? " (as recorded)"
                                                     : " (DIFFERS from the recorded " + it->second + ")";
      if (opt.json)
        runs[approach] = {{"result", eval::run_json(model, run)},
                          {"as_recorded", it != recorded.end() && it->second == now}};
      else
        std::printf("trial %d %-14s %s%s\n", opt.trial, approach.c_str(), now.c_str(), check.c_str());
      if (it != recorded.end() && it->second != now)
        log("warning: trial " + std::to_string(opt.trial) + " " + approach + " did not reproduce: " + now + " now, " +
            it->second + " in " + csv_file);
    }
  });
  if (opt.json) std::cout << nlohmann::json{{"trial", opt.trial}, {"runs", runs}}.dump(2) << "\n";
  log("wrote trial " + std::to_string(opt.trial) + "'s models and runs to " + opt.output);
}

// evaluate(config) with the trials spread over the processes of an MPI job (distributed.hpp):
// rank 0 gathers every trial's runs and summarises them as evaluate() does, so its result is the
// one process's bit for bit. The other ranks return an empty result, to print nothing.
eval::EvalResult evaluate_over_processes(const eval::EvalConfig& config) {
  const eval::TrialRunner runner(config);
  std::vector<std::vector<eval::TrialRun>> per_trial(static_cast<size_t>(config.trials));
  int done = 0;
  const bool reports = run_work_items(
      config.trials, config.threads,
      [&](int t) {
        // An interrupted trial is sent as unfinished (no runs), as evaluate() leaves it.
        return eval::serialise_trial_runs(interrupt_requested() ? std::vector<eval::TrialRun>{} : runner.run(t));
      },
      [&](int t, std::string bytes) {
        per_trial[static_cast<size_t>(t)] = eval::parse_trial_runs(bytes);
        if (config.progress) config.progress(++done, config.trials);
      });
  if (!reports) return {};
  return eval::summarise_trials(config, runner.scene_name(), std::move(per_trial));
}

}  // namespace

std::string eval_table_legend() {
  return "columns (error cases, summed over the trials; docs/evaluation.md):\n" + eval::result_columns_text();
}

std::string eval_table(const eval::EvalResult& r, bool legend) {
  std::string out;
  char buf[320];
  const std::map<std::string, double> p = eval::versus_sync(r);
  std::snprintf(buf, sizeof(buf), "%-14s %9s %17s %9s  %5s %4s %5s %5s %5s  %s\n", "approach", "success", "wilson95",
                "p_vs_sync", "early", "late", "wrong", "async", "stuck", "failures");
  out += buf;
  for (const auto& name : r.config.approaches) {
    const auto& s = r.approaches.at(name);
    const auto [lo, hi] = eval::wilson95(s.successes, s.trials);
    std::string failures;
    for (const auto& [reason, n] : s.failures) failures += reason + "=" + std::to_string(n) + " ";
    char pv[32] = "-";
    if (const auto it = p.find(name); it != p.end()) std::snprintf(pv, sizeof(pv), "%.2g", it->second);
    std::snprintf(buf, sizeof(buf), "%-14s %4d/%-4d [%5.1f%%, %5.1f%%] %9s  %5d %4d %5d %5d %5d  %s\n", name.c_str(),
                  s.successes, s.trials, 100 * lo, 100 * hi, pv, s.error_cases.early, s.error_cases.late,
                  s.error_cases.wrong_successor, s.error_cases.async_sync_point, s.error_cases.stuck, failures.c_str());
    out += buf;
  }
  if (legend) out += eval_table_legend();
  if (!r.config.faults.empty()) {
    std::string faults;
    for (const auto& f : r.config.faults) faults += (faults.empty() ? "" : ", ") + f;
    out += "faults: " + faults + "\n";
    std::snprintf(buf, sizeof(buf), "%-14s %22s %15s\n", "approach", "sync group violations", "stalled trials");
    out += buf;
    for (const auto& name : r.config.approaches) {
      const auto& s = r.approaches.at(name);
      std::snprintf(buf, sizeof(buf), "%-14s %22d %15d\n", name.c_str(), s.sync_group_violations, s.stalled_trials);
      out += buf;
    }
  }
  return out;
}

Runner add_eval(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("eval", "Compare the approaches over many closed-loop trials in a scene");
  sub->add_option("--scene", opt->scene, scene_option_help())->capture_default_str();
  CLI::Option* trials = sub->add_option("--trials", opt->config.trials, "Number of trials (required unless --rerun)")
                            ->check(in_range(1, 100000, true));
  sub->add_option("--approaches", opt->approaches, "Comma-separated: " + joined(eval::approach_names()))
      ->check(CLI::Validator([](std::string& s) { return eval::check_approach_names(split_list(s)); }, "LIST"))
      ->capture_default_str();
  sub->add_option("--labels", opt->labels, "Learn from the teacher's labels (truth) or the Segmenter's (segmented)")
      ->check(CLI::IsMember({"truth", "segmented"}))
      ->capture_default_str();
  sub->add_option("--teacher", opt->teacher, teacher_option_help())
      ->check(CLI::IsMember({"scripted", "human"}))
      ->capture_default_str();
  sub->add_option("--labelling", opt->labelling,
                  "How every approach labels its training data: " + labelling_option_help())
      ->check(CLI::IsMember({"seqsync", "thesis"}))
      ->capture_default_str();
  sub->add_option("--classifier", opt->classifier, "Classifier of every approach: " + classifier_help())
      ->check(CLI::IsMember(classifier_names()))
      ->capture_default_str();
  sub->add_option("--demos", opt->config.demos, "Demonstrations per trial")->capture_default_str();
  sub->add_option("--threads", opt->config.threads, "Trials in parallel (0: all cores)")
      ->transform(thread_count())
      ->capture_default_str();
  sub->add_option("--fault", opt->config.faults,
                  "Inject a fault in every reproduction (repeatable): block:FLOW:AT:SECONDS, freeze:FEATURE:AT:TICKS, "
                  "drop:FEATURE:AT:TICKS, nan:AT:TICKS, delay:FLOW:SECONDS, knock:AT[:VX,VY,VZ] (docs/evaluation.md)");
  sub->add_option("--seed", opt->config.seed, "Seed of the whole evaluation")
      ->check(non_negative_integer())
      ->capture_default_str();
  sub->add_option("--require-success", opt->require_success,
                  "Exit with 3 when the first approach of --approaches succeeds in fewer than this fraction of the "
                  "trials (0 to 1; the results are printed and written all the same)")
      ->check(fraction());
  sub->add_flag("--json", opt->json, "Print one JSON object");
  sub->add_option("-o,--output", opt->output,
                  "Also write config.json, results.json and trials.csv to this folder (with --rerun: the rerun's "
                  "folder)")
      ->type_name("DIR");
  CLI::Option* keep = sub->add_flag(
      "--keep-runs", opt->keep_runs,
      "With -o: keep every trial's model and run folder, runs/trial_KKKK/APPROACH/ (model.json and reproduce's run "
      "files; seqsync view opens them)");
  CLI::Option* rerun = sub->add_option("--rerun", opt->rerun,
                                       "Run one trial of an earlier `eval -o DIR` again, exactly: DIR (with --trial "
                                       "and -o; --approaches picks some of its approaches)")
                           ->type_name("DIR")
                           ->excludes(trials)
                           ->excludes(keep);
  sub->add_option("--trial", opt->trial, "With --rerun: the trial (as in trials.csv)")
      ->check(in_range(0, 99999, true))
      ->needs(rerun);
  sub->add_flag("--force", opt->force, "Replace an existing non-empty output folder");
  add_max_memory_option(sub, opt->max_memory);
  sub->footer("The table's columns (results.json and trials.csv: docs/formats.md):\n" + eval::result_columns_text());
  return [opt, sub]() {
    if (!opt->rerun.empty()) return rerun_trial(*opt, sub->get_option("--approaches")->count() > 0);
    if (sub->get_option("--trials")->count() == 0) throw ConfigError("--trials is required (or --rerun DIR)");
    if (opt->keep_runs && opt->output.empty()) throw ConfigError("--keep-runs: needs -o DIR to keep the runs in");
    // The runs are written where they ran: under MPI that is another process, without rank 0's folder.
    if (opt->keep_runs && mpi_launched())
      throw ConfigError("--keep-runs: not under MPI (run the trials to keep in one process, or --rerun them)");
    opt->config.scene = opt->scene;
    opt->config.approaches = split_list(opt->approaches);
    parse_classifier_type(opt->classifier, opt->config.classifier);
    opt->config.segmented = opt->labels == "segmented";
    sim::parse_teacher_kind(opt->teacher, opt->config.teacher);
    opt->config.thesis_labelling = opt->labelling == "thesis";
    if (const std::string s = eval::check(opt->config); !s.empty()) throw ConfigError(s);
    check_memory(eval::eval_bytes(opt->config), opt->max_memory, "eval",
                 "--demos per trial x the trials running at once (--threads)", "lower --demos or --threads");
    if (!opt->output.empty()) check_folder_output(opt->output, opt->force);
    const bool tty = isatty(STDERR_FILENO) != 0;
    opt->config.progress = [tty](int done, int total) {
      if (tty) {
        const int width = 30, filled = width * done / total;
        std::fprintf(stderr, "\rseqsync: eval [%s%s] %d/%d", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), done, total);
        if (done == total) std::fprintf(stderr, "\n");
      } else {
        std::fprintf(stderr, "seqsync: eval: trial %d/%d done\n", done, total);
      }
    };
    // Interrupted, eval keeps the trials it finished: printed, and written with -o.
    const CooperativeInterrupt cooperative;
    auto run = [&]() { return mpi_launched() ? evaluate_over_processes(opt->config) : eval::evaluate(opt->config); };
    eval::EvalResult result;
    if (opt->output.empty() || !reporting_process()) {
      result = run();
      if (!reporting_process()) return;  // rank 0 of an MPI job prints and writes
    } else {
      // The folder is filled while the trials run (--keep-runs writes each run as it ends) and
      // appears, whole, when the evaluation is done.
      write_folder_atomically(opt->output, opt->force, [&](const std::filesystem::path& dir) {
        std::mutex runs_mutex;
        const auto scene = sim::SceneModel::load(opt->scene);  // the runs' qpos.csv columns
        if (opt->keep_runs) {
          opt->config.on_run = [&](int trial, const std::string& approach, const SkillModel& model,
                                   const eval::ReproduceRun& run) {
            const std::filesystem::path run_dir = dir / "runs" / trial_folder(trial) / approach;
            {
              std::lock_guard<std::mutex> lock(runs_mutex);  // create_directories of shared parents
              std::filesystem::create_directories(run_dir);
            }
            write_text(run_dir / "model.json", model_to_json(model));
            eval::write_run_files(run_dir, model, run, *scene, opt->scene);
          };
        }
        result = run();
        write_text(dir / "config.json", eval::eval_config_json(opt->config).dump(2) + "\n");
        write_text(dir / "results.json", eval::eval_json(result).dump(2) + "\n");
        write_text(dir / "trials.csv", trials_csv(result, scene_flows(opt->scene)));
      });
    }
    const nlohmann::json j = eval::eval_json(result);
    if (opt->json)
      std::cout << j.dump(2) << "\n";
    else
      std::cout << eval_table(result, /*legend=*/true);
    std::cout << std::flush;
    if (result.interrupted) {
      throw Interrupted(interrupt_signal(), "interrupted: " + std::to_string(result.finished_trials) + " of " +
                                                counted(opt->config.trials, "trial") + " finished and reported" +
                                                (opt->output.empty() ? "" : " (written to " + opt->output + ")"));
    }
    if (opt->require_success >= 0.0) {
      const std::string& first = opt->config.approaches.front();
      const eval::ApproachSummary& s = result.approaches.at(first);
      if (s.successes < opt->require_success * s.trials) {
        char rate[64];
        std::snprintf(rate, sizeof(rate), "%.3g, below --require-success %.3g", s.rate(), opt->require_success);
        throw TaskFailed("eval: " + first + " succeeded in " + std::to_string(s.successes) + " of " +
                         counted(s.trials, "trial") + " (" + rate + ")");
      }
    }
  };
}

}  // namespace seqsync::cli
