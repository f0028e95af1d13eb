// seqsync replay MODEL.json DEMO.csv [--start FLOW=SECONDS]... [--json] [--timing] [--allow-task-mismatch]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli_common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/execute/executor.hpp"
#include "seqsync/learn/model_json.hpp"

namespace seqsync::cli {

namespace {
struct Options {
  std::string model, csv;
  std::vector<std::string> starts;
  bool json = false, timing = false, allow_task_mismatch = false;
};
}  // namespace

Runner add_replay(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("replay", "Feed a recorded demonstration through the executor, open loop");
  sub->add_option("MODEL", opt->model, "Model file (from seqsync learn)")->required();
  sub->add_option("DEMO_CSV", opt->csv, "Demonstration CSV (the model's features; labels ignored)")->required();
  sub->add_option("--start", opt->starts, "Delay a flow's start: FLOW=SECONDS after the CSV's first t")
      ->type_name("FLOW=SECONDS");
  sub->add_flag("--json", opt->json, "Print one JSON object");
  sub->add_flag("--timing", opt->timing, "Also time every executor step (p50, p99, mean in microseconds)");
  sub->add_flag("--allow-task-mismatch", opt->allow_task_mismatch,
                "Replay even when the CSV's task.json names another task than the model's");
  return [opt]() {
    const SkillModel model = load_model(opt->model);
    // The CSV's set names its task in task.json beside it: a model of another task is refused.
    const std::filesystem::path task_json = std::filesystem::path(opt->csv).parent_path() / "task.json";
    if (!opt->allow_task_mismatch && std::filesystem::is_regular_file(task_json)) {
      const Task task = parse_task_json(read_file(task_json), task_json.string());
      if (const std::string s = check_task_name(model, task.name); !s.empty()) throw InputError(opt->csv, 0, s);
    }
    DemoSet set;
    set.task = model.task;
    const Demonstration demo = parse_demo_csv(read_file(opt->csv), opt->csv, set);
    const std::vector<double> offsets = parse_start_offsets(
        opt->starts, model.task, demo.t[demo.num_samples() - 1] - demo.t[0], "the end of " + opt->csv);
    const auto names = model.mp_names();

    ExecutorState state(model);
    std::vector<double> starts(offsets.size());
    for (size_t c = 0; c < offsets.size(); ++c) starts[c] = demo.t[0] + offsets[c];
    reset(model, state, starts);

    nlohmann::json flows = nlohmann::json::object();
    for (const auto& f : model.flows) flows[f.name] = nlohmann::json::array();
    nlohmann::json events = nlohmann::json::array();
    nlohmann::json stalled = nlohmann::json::object();  // flow -> first tick stalled, in its MP since
    std::vector<double> step_us;
    if (opt->timing) step_us.reserve(demo.num_samples());
    bool warned = false;  // about a sample outside the model's training range: once
    for (int i = 0; i < demo.num_samples(); ++i) {
      const double t = demo.t[i];
      if (const int f = warned ? -1 : out_of_training_range(model, demo.F.col(i)); f >= 0) {
        log("warning: " + opt->csv + ":" + std::to_string(i + 2) + ": " +
            training_range_message(model, f, demo.F(f, i)));
        warned = true;
      }
      const auto t0 = std::chrono::steady_clock::now();
      const StepResult r = step(model, state, t, demo.F.col(i).data(), static_cast<int>(demo.F.rows()));
      if (opt->timing)
        step_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      if (r != StepResult::ok)
        throw InputError(opt->csv, i + 2, std::string("executor rejected the sample: ") + to_string(r));
      for (size_t c = 0; c < model.flows.size(); ++c) {
        const FlowState& f = state.flows[c];
        if (f.switched) flows[model.flows[c].name].push_back({{"mp", model.flows[c].nodes[f.node].mp}, {"start", t}});
        if (f.status == FlowStatus::stalled && !stalled.contains(model.flows[c].name))
          stalled[model.flows[c].name] = {{"at", t}, {"since", f.entered_at}};
      }
      for (int k = 0; k < state.num_fired; ++k) {
        const int g = state.fired_groups[k];
        nlohmann::json members = nlohmann::json::array();
        for (const auto& id : model.sync_groups[g]) members.push_back(model_transition_json(model, id));
        events.push_back({{"group", g}, {"time", t}, {"transitions", members}});
      }
    }
    nlohmann::json timing;
    if (opt->timing) {
      const TimingSummary ts = summarise_times(std::move(step_us));
      timing = {{"steps", ts.count}, {"p50_us", ts.p50}, {"p99_us", ts.p99}, {"mean_us", ts.mean}, {"max_us", ts.max}};
    }
    if (opt->json) {
      nlohmann::json out{{"flows", flows}, {"sync_events", events}, {"stalled", stalled}};
      if (opt->timing) out["timing"] = timing;
      std::cout << out.dump(2) << "\n";
      return;
    }
    for (const auto& f : model.flows) {
      std::printf("%s:", f.name.c_str());
      for (const auto& e : flows[f.name])
        std::printf("  %.3f %s", e["start"].get<double>(), e["mp"].get<std::string>().c_str());
      std::printf("\n");
    }
    for (const auto& e : events)
      std::printf("sync group %d switched at %.3f s\n", e["group"].get<int>(), e["time"].get<double>());
    for (const auto& [flow, s] : stalled.items())
      std::printf("%s stalled at %.3f s (at its sync group since %.3f s)\n", flow.c_str(), s["at"].get<double>(),
                  s["since"].get<double>());
    if (opt->timing)
      std::printf("executor step: %d steps, p50 %.3f us, p99 %.3f us, mean %.3f us\n", timing["steps"].get<int>(),
                  timing["p50_us"].get<double>(), timing["p99_us"].get<double>(), timing["mean_us"].get<double>());
  };
}

}  // namespace seqsync::cli
