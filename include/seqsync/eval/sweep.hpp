// A parameter sweep (`seqsync sweep GRID.json`): the evaluation of every cell of a grid over
// learner and scene parameters (the Cartesian product of the grid's axes), each cell an
// evaluate() of the grid's config with the cell's values, trials seeded as in a plain evaluation
// (cell results equal `seqsync eval` with the same settings). docs/formats.md, "Sweep grid".
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "seqsync/eval/evaluate.hpp"
#include "seqsync/eval/trial_runs.hpp"

namespace seqsync::eval {

// The parameters a grid can vary along an axis or fix in its "settings", in the order of the
// table (demos, noise, max_start_offset, mean_threshold, var_threshold, min_support, thresholds,
// classifier, C, labels, labelling, teacher), each with what it sets.
struct SweepParameter {
  std::string name, help;
};
const std::vector<SweepParameter>& sweep_parameters();

// An axis: a parameter and its values (numbers or names, as in the file).
struct SweepAxis {
  std::string parameter;
  std::vector<nlohmann::json> values;
};

struct SweepGrid {
  EvalConfig base;  // scene, trials, seed, approaches and the fixed settings
  std::vector<SweepAxis> axes;
};

// Reads a grid file's text; `file` names it in errors. Throws InputError "FILE: PATH: problem"
// naming the key (axes[1].values[0]) on a bad grid, before anything runs.
SweepGrid read_sweep_grid(const std::string& text, const std::string& file);

// A cell: one value per axis (axes order) and the evaluation config they give.
struct SweepCell {
  std::vector<nlohmann::json> values;
  EvalConfig config;
};
// Every cell, the first axis varying slowest (nested loops in axes order).
std::vector<SweepCell> sweep_cells(const SweepGrid& grid);

struct SweepResult {
  std::vector<SweepAxis> axes;
  std::vector<SweepCell> cells;
  std::vector<EvalResult> results;  // per cell
  bool interrupted = false;         // some cell has unfinished trials
};

// A sweep as work items, one per cell and trial (item = cell x trials + trial), for spreading them
// over threads or processes: run(item) anywhere, add(item, runs) where the results are gathered.
class SweepRun {
 public:
  // Checks every cell's config and loads its scene; throws ConfigError naming the cell.
  explicit SweepRun(const SweepGrid& grid);
  int items() const;
  int cells() const { return static_cast<int>(cells_.size()); }
  std::vector<TrialRun> run(int item) const;  // thread-safe
  // Records an item's runs (empty: unfinished); returns the cell it completed, or -1.
  int add(int item, std::vector<TrialRun> runs);
  const EvalResult& cell_result(int cell) const { return results_[static_cast<size_t>(cell)]; }
  const SweepCell& cell(int c) const { return cells_[static_cast<size_t>(c)]; }
  // The whole sweep once every item was added.
  SweepResult result() const;

 private:
  SweepGrid grid_;
  std::vector<SweepCell> cells_;
  std::vector<std::unique_ptr<TrialRunner>> runners_;
  std::vector<std::vector<std::vector<TrialRun>>> per_cell_;  // [cell][trial]
  std::vector<int> added_;
  std::vector<EvalResult> results_;
};

// Runs a sweep in this process on `threads` threads (0: all cores), the items of every cell in
// parallel; on_cell(cell, result) after each finished cell (serialised).
SweepResult sweep(const SweepGrid& grid, int threads, const std::function<void(int, const EvalResult&)>& on_cell = {});

// A cell's values as text: a number's shortest round-trip form (number_text), a name as it is.
std::string sweep_value_text(const nlohmann::json& value);

// `seqsync sweep --json` and results.json: {"format", "version", "scene", "trials", "seed",
// "axes": [{"parameter", "values"}], "cells": [{"values": {PARAMETER: VALUE}, "result": eval_json}]}.
nlohmann::json sweep_json(const SweepResult& result);

// sweep.csv: a row per cell and approach: cell, one column per axis, approach, successes, trials,
// rate, wilson95_low, wilson95_high, p_vs_sync, the error cases.
std::string sweep_csv(const SweepResult& result);

}  // namespace seqsync::eval
