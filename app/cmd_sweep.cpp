// seqsync sweep GRID.json [--threads T] [--json] [-o DIR] [--force] [--max-memory SIZE]
// Every cell of a grid over learner and scene parameters evaluated as `seqsync eval` would
// (docs/formats.md, "Sweep grid"); under mpirun the cells' trials spread over the processes.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "distributed.hpp"
#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/interrupt.hpp"
#include "seqsync/eval/sweep.hpp"

namespace seqsync::cli {

namespace {

struct Options {
  std::string grid, output;
  int threads = 0;
  bool json = false, force = false;
  std::uint64_t max_memory = 0;
};

// A table per cell and approach: the cell's values, then eval's success and Wilson interval.
std::string sweep_table(const eval::SweepResult& r) {
  std::vector<size_t> width;
  for (size_t a = 0; a < r.axes.size(); ++a) {
    size_t w = r.axes[a].parameter.size();
    for (const auto& v : r.axes[a].values) w = std::max(w, eval::sweep_value_text(v).size());
    width.push_back(w);
  }
  auto padded = [](const std::string& s, size_t w) { return s + std::string(w > s.size() ? w - s.size() : 0, ' '); };
  std::string out = padded("cell", 5);
  for (size_t a = 0; a < r.axes.size(); ++a) out += padded(r.axes[a].parameter, width[a] + 2);
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%-14s %9s %17s\n", "approach", "success", "wilson95");
  out += buf;
  for (size_t c = 0; c < r.cells.size(); ++c) {
    const eval::EvalResult& e = r.results[c];
    for (const std::string& name : e.config.approaches) {
      const eval::ApproachSummary& s = e.approaches.at(name);
      const auto [lo, hi] = eval::wilson95(s.successes, s.trials);
      out += padded(std::to_string(c + 1), 5);
      for (size_t a = 0; a < r.axes.size(); ++a)
        out += padded(eval::sweep_value_text(r.cells[c].values[a]), width[a] + 2);
      std::snprintf(buf, sizeof(buf), "%-14s %4d/%-4d [%5.1f%%, %5.1f%%]\n", name.c_str(), s.successes, s.trials,
                    100 * lo, 100 * hi);
      out += buf;
    }
  }
  return out;
}

// "sweep: 2/4 cells done: cell 3 (noise=0.004, demos=10): sync 3/4, local 1/4"
std::string cell_line(const eval::SweepRun& run, const std::vector<eval::SweepAxis>& axes, int cell, int done) {
  std::string line = "sweep: " + std::to_string(done) + "/" + std::to_string(run.cells()) + " cells done: cell " +
                     std::to_string(cell + 1) + " (";
  for (size_t a = 0; a < axes.size(); ++a)
    line += (a == 0 ? "" : ", ") + axes[a].parameter + "=" + eval::sweep_value_text(run.cell(cell).values[a]);
  line += "):";
  const eval::EvalResult& r = run.cell_result(cell);
  for (size_t k = 0; k < r.config.approaches.size(); ++k) {
    const eval::ApproachSummary& s = r.approaches.at(r.config.approaches[k]);
    line += (k == 0 ? " " : ", ") + r.config.approaches[k] + " " + std::to_string(s.successes) + "/" +
            std::to_string(s.trials);
  }
  return line;
}

}  // namespace

Runner add_sweep(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "sweep", "Evaluate every cell of a grid over learner and scene parameters (a JSON file; docs/formats.md)");
  sub->add_option("grid", opt->grid, "The grid file (GRID.json)")->required();
  sub->add_option("--threads", opt->threads, "Trials in parallel, per process (0: all cores)")
      ->transform(thread_count())
      ->capture_default_str();
  sub->add_flag("--json", opt->json, "Print one JSON object");
  sub->add_option("-o,--output", opt->output, "Also write results.json and sweep.csv to this folder");
  sub->add_flag("--force", opt->force, "Replace an existing non-empty output folder");
  add_max_memory_option(sub, opt->max_memory);
  return [opt]() {
    eval::SweepGrid grid = eval::read_sweep_grid(read_file(opt->grid), opt->grid);
    grid.base.threads = opt->threads;
    const std::vector<eval::SweepCell> cells = eval::sweep_cells(grid);
    std::uint64_t bytes = 0;
    for (const eval::SweepCell& c : cells)
      if (eval::check(c.config).empty()) bytes = std::max(bytes, eval::eval_bytes(c.config));
    check_memory(bytes, opt->max_memory, "sweep", "--demos per trial x the trials running at once (--threads)",
                 "lower demos or --threads");
    if (!opt->output.empty()) check_folder_output(opt->output, opt->force);
    eval::SweepRun run(grid);
    // Interrupted, sweep keeps the trials it finished: printed, and written with -o.
    const CooperativeInterrupt cooperative;
    int done = 0;
    const bool reports = run_work_items(
        run.items(), opt->threads,
        [&](int item) {
          return eval::serialise_trial_runs(interrupt_requested() ? std::vector<eval::TrialRun>{} : run.run(item));
        },
        [&](int item, std::string bytes) {
          const int cell = run.add(item, eval::parse_trial_runs(bytes));
          if (cell >= 0) log(cell_line(run, grid.axes, cell, ++done));
        });
    if (!reports) return;  // rank 0 of an MPI job prints and writes
    const eval::SweepResult result = run.result();
    const nlohmann::json j = eval::sweep_json(result);
    if (!opt->output.empty()) {
      write_folder_atomically(opt->output, opt->force, [&](const std::filesystem::path& dir) {
        write_text(dir / "results.json", j.dump(2) + "\n");
        write_text(dir / "sweep.csv", eval::sweep_csv(result));
      });
    }
    std::cout << (opt->json ? j.dump(2) + "\n" : sweep_table(result)) << std::flush;
    if (result.interrupted)
      throw Interrupted(interrupt_signal(), std::string("interrupted: the finished trials are reported") +
                                                (opt->output.empty() ? "" : " (written to " + opt->output + ")"));
  };
}

}  // namespace seqsync::cli
