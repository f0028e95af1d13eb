#include "seqsync/eval/sweep.hpp"

#include <algorithm>
#include <climits>
#include <map>
#include <mutex>
#include <sstream>

#include "seqsync/data/error.hpp"
#include "seqsync/data/interrupt.hpp"
#include "seqsync/data/json_field.hpp"
#include "seqsync/data/json_util.hpp"
#include "seqsync/data/parallel.hpp"
#include "seqsync/data/text_fields.hpp"
#include "seqsync/eval/results_json.hpp"
#include "seqsync/learn/classifier_registry.hpp"

namespace seqsync::eval {

namespace {

constexpr int kMaxCells = 10000;
constexpr long long kMaxItems = 1000000;  // cells x trials

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// A name-valued parameter's value: one of `names`.
std::string one_of(const JsonField& v, const std::vector<std::string>& names) {
  const std::string s = v.name();
  if (std::find(names.begin(), names.end(), s) == names.end()) v.fail("'" + s + "' is none of " + joined(names));
  return s;
}

// The one table of sweepable parameters: each reads and checks its value from the grid file (errors
// name the file and key) and sets it in the evaluation config.
struct ParameterRow {
  const char* name;
  const char* help;
  void (*apply)(const JsonField& value, EvalConfig& config);
};

const ParameterRow kParameters[] = {
    {"demos", "demonstrations per trial (EvalConfig::demos, eval --demos), an integer in [2, 1000]",
     [](const JsonField& v, EvalConfig& c) { c.demos = static_cast<int>(v.integer(2, 1000)); }},
    {"noise", "m: sensor noise on the executor's position features (EvalConfig::noise), >= 0",
     [](const JsonField& v, EvalConfig& c) { c.noise = v.non_negative(); }},
    {"max_start_offset", "s: one flow starts uniformly within [0, this] later (EvalConfig::max_start_offset), >= 0",
     [](const JsonField& v, EvalConfig& c) { c.max_start_offset = v.non_negative(); }},
    {"mean_threshold", "s: synchronisation points' |mean| threshold (learn --mean-threshold), > 0",
     [](const JsonField& v, EvalConfig& c) { c.sync.mean_threshold = v.positive(); }},
    {"var_threshold", "s^2: synchronisation points' variance threshold (learn --var-threshold), > 0",
     [](const JsonField& v, EvalConfig& c) { c.sync.var_threshold = v.positive(); }},
    {"min_support", "synchronisation points' support (learn --min-support), in (0, 1]",
     [](const JsonField& v, EvalConfig& c) {
       c.sync.min_support = v.number(0.0, 1.0);
       if (!(c.sync.min_support > 0.0)) v.fail("must be in (0, 1]");
     }},
    {"thresholds", "fixed | auto: how the synchronisation-point thresholds are chosen (learn --thresholds)",
     [](const JsonField& v, EvalConfig& c) {
       parse_threshold_method(one_of(v, {"fixed", "auto"}), c.sync.method);
     }},
    {"classifier", "the classifier of every approach (eval --classifier)",
     [](const JsonField& v, EvalConfig& c) { parse_classifier_type(one_of(v, classifier_names()), c.classifier); }},
    {"C", "the classifier's C, fixed (its cross-validation chooses from this value only), > 0",
     [](const JsonField& v, EvalConfig& c) { c.classifier_C = {v.positive()}; }},
    {"labels", "truth | segmented: learn from the teacher's or the Segmenter's labels (eval --labels)",
     [](const JsonField& v, EvalConfig& c) {
       c.segmented = one_of(v, {"truth", "segmented"}) == "segmented";
     }},
    {"labelling", "seqsync | thesis: how every approach labels its training data (eval --labelling)",
     [](const JsonField& v, EvalConfig& c) {
       c.thesis_labelling = one_of(v, {"seqsync", "thesis"}) == "thesis";
     }},
    {"teacher", "scripted | human: the teacher of every trial's demonstrations (eval --teacher)",
     [](const JsonField& v, EvalConfig& c) {
       sim::parse_teacher_kind(one_of(v, {"scripted", "human"}), c.teacher);
     }},
};

const ParameterRow* find_parameter(const std::string& name) {
  for (const ParameterRow& p : kParameters)
    if (name == p.name) return &p;
  return nullptr;
}

[[noreturn]] void unknown_parameter(const JsonField& where, const std::string& name) {
  std::vector<std::string> names;
  for (const ParameterRow& row : kParameters) names.push_back(row.name);
  where.fail("unknown parameter '" + name + "' (parameters: " + joined(names) + ")");
}

const ParameterRow& parameter_of(const JsonField& name_field) {
  const std::string name = name_field.name();
  const ParameterRow* p = find_parameter(name);
  if (p == nullptr) unknown_parameter(name_field, name);
  return *p;
}

void apply_value(const std::string& parameter, const nlohmann::json& value, EvalConfig& config) {
  find_parameter(parameter)->apply(JsonField(value, "", parameter), config);
}

}  // namespace

const std::vector<SweepParameter>& sweep_parameters() {
  static const std::vector<SweepParameter> table = [] {
    std::vector<SweepParameter> out;
    for (const ParameterRow& p : kParameters) out.push_back({p.name, p.help});
    return out;
  }();
  return table;
}

SweepGrid read_sweep_grid(const std::string& text, const std::string& file) {
  const nlohmann::json doc = parse_json_text(text, file);
  const JsonField root(doc, file);
  root.check_format("seqsync-sweep");
  root.allow_only({"format", "version", "description", "scene", "trials", "seed", "approaches", "settings", "axes"});
  SweepGrid grid;
  EvalConfig& base = grid.base;
  if (root.has("description")) root["description"].string();
  if (root.has("scene")) base.scene = root["scene"].name();
  base.trials = static_cast<int>(root["trials"].integer(1, 100000));
  if (root.has("seed")) base.seed = static_cast<std::uint64_t>(root["seed"].integer(0, LLONG_MAX));
  if (root.has("approaches")) {
    const JsonField a = root["approaches"];
    base.approaches = a.names();
    if (base.approaches.empty()) a.fail("expected at least one approach");
    const std::vector<JsonField> items = a.items();
    for (size_t i = 0; i < items.size(); ++i) {
      LearnerConfig lc;
      if (!approach_config(base.approaches[i], lc))
        items[i].fail("unknown approach '" + base.approaches[i] + "' (approaches: " + joined(approach_names()) + ")");
      for (size_t j = 0; j < i; ++j)
        if (base.approaches[j] == base.approaches[i]) items[i].fail("repeats approaches[" + std::to_string(j) + "]");
    }
  }
  std::vector<std::string> fixed;
  if (auto settings = root.find("settings")) {
    for (const auto& [name, value] : settings->members()) {
      const ParameterRow* p = find_parameter(name);
      if (p == nullptr) unknown_parameter(value, name);
      p->apply(value, base);
      fixed.push_back(name);
    }
  }
  const JsonField axes = root["axes"];
  const std::vector<JsonField> axis_fields = axes.items();
  if (axis_fields.empty()) axes.fail("expected at least one axis");
  long long cells = 1;
  for (size_t a = 0; a < axis_fields.size(); ++a) {
    const JsonField& af = axis_fields[a];
    af.allow_only({"parameter", "values"});
    const ParameterRow& p = parameter_of(af["parameter"]);
    SweepAxis axis;
    axis.parameter = p.name;
    for (size_t b = 0; b < a; ++b)
      if (grid.axes[b].parameter == axis.parameter)
        af["parameter"].fail("'" + axis.parameter + "' is already axes[" + std::to_string(b) + "]");
    if (std::find(fixed.begin(), fixed.end(), axis.parameter) != fixed.end())
      af["parameter"].fail("'" + axis.parameter + "' is also fixed in settings");
    const JsonField values = af["values"];
    const std::vector<JsonField> items = values.items();
    if (items.empty()) values.fail("expected at least one value");
    for (size_t k = 0; k < items.size(); ++k) {
      EvalConfig probe = base;
      p.apply(items[k], probe);  // checks the value
      for (size_t j = 0; j < k; ++j)
        if (items[j].value() == items[k].value()) items[k].fail("repeats values[" + std::to_string(j) + "]");
      axis.values.push_back(items[k].value());
    }
    cells *= static_cast<long long>(items.size());
    if (cells > kMaxCells) values.fail("the grid has more than " + std::to_string(kMaxCells) + " cells");
    grid.axes.push_back(std::move(axis));
  }
  if (cells * base.trials > kMaxItems)
    root["trials"].fail("cells x trials is " + std::to_string(cells * base.trials) + ", more than " +
                        std::to_string(kMaxItems));
  return grid;
}

std::vector<SweepCell> sweep_cells(const SweepGrid& grid) {
  std::vector<SweepCell> cells(1);
  cells[0].config = grid.base;
  for (const SweepAxis& axis : grid.axes) {
    std::vector<SweepCell> next;
    for (const SweepCell& c : cells)
      for (const nlohmann::json& v : axis.values) {
        SweepCell n = c;
        n.values.push_back(v);
        apply_value(axis.parameter, v, n.config);
        next.push_back(std::move(n));
      }
    cells = std::move(next);
  }
  return cells;
}

std::string sweep_value_text(const nlohmann::json& value) {
  return value.is_string() ? value.get<std::string>() : number_text(value.get<double>());
}

namespace {

std::string cell_name(const std::vector<SweepAxis>& axes, const SweepCell& cell) {
  std::string out;
  for (size_t a = 0; a < axes.size(); ++a)
    out += (a == 0 ? "" : ", ") + axes[a].parameter + "=" + sweep_value_text(cell.values[a]);
  return out;
}

}  // namespace

SweepRun::SweepRun(const SweepGrid& grid) : grid_(grid), cells_(sweep_cells(grid)) {
  for (size_t c = 0; c < cells_.size(); ++c) {
    if (const std::string s = check(cells_[c].config); !s.empty())
      throw ConfigError("sweep cell " + std::to_string(c + 1) + " (" + cell_name(grid_.axes, cells_[c]) + "): " + s);
    runners_.push_back(std::make_unique<TrialRunner>(cells_[c].config));
  }
  per_cell_.assign(cells_.size(), std::vector<std::vector<TrialRun>>(static_cast<size_t>(grid_.base.trials)));
  added_.assign(cells_.size(), 0);
  results_.resize(cells_.size());
}

int SweepRun::items() const { return static_cast<int>(cells_.size()) * grid_.base.trials; }

std::vector<TrialRun> SweepRun::run(int item) const {
  return runners_[static_cast<size_t>(item / grid_.base.trials)]->run(item % grid_.base.trials);
}

int SweepRun::add(int item, std::vector<TrialRun> runs) {
  const int trials = grid_.base.trials;
  const auto c = static_cast<size_t>(item / trials);
  per_cell_[c][static_cast<size_t>(item % trials)] = std::move(runs);
  if (++added_[c] < trials) return -1;
  results_[c] = summarise_trials(cells_[c].config, runners_[c]->scene_name(), std::move(per_cell_[c]));
  return static_cast<int>(c);
}

SweepResult SweepRun::result() const {
  SweepResult r;
  r.axes = grid_.axes;
  r.cells = cells_;
  r.results = results_;
  for (const EvalResult& e : results_) r.interrupted = r.interrupted || e.interrupted;
  return r;
}

SweepResult sweep(const SweepGrid& grid, int threads, const std::function<void(int, const EvalResult&)>& on_cell) {
  SweepRun run(grid);
  std::mutex add_mutex;
  run_parallel(run.items(), threads, [&](int item) {
    std::vector<TrialRun> runs = interrupt_requested() ? std::vector<TrialRun>{} : run.run(item);
    std::lock_guard<std::mutex> lock(add_mutex);
    const int cell = run.add(item, std::move(runs));
    if (cell >= 0 && on_cell) on_cell(cell, run.cell_result(cell));
  });
  return run.result();
}

nlohmann::json sweep_json(const SweepResult& result) {
  nlohmann::json axes = nlohmann::json::array();
  for (const SweepAxis& a : result.axes) axes.push_back({{"parameter", a.parameter}, {"values", a.values}});
  nlohmann::json cells = nlohmann::json::array();
  for (size_t c = 0; c < result.cells.size(); ++c) {
    nlohmann::json values = nlohmann::json::object();
    for (size_t a = 0; a < result.axes.size(); ++a) values[result.axes[a].parameter] = result.cells[c].values[a];
    cells.push_back({{"values", values}, {"result", eval_json(result.results[c])}});
  }
  const EvalConfig& base = result.cells.empty() ? EvalConfig{} : result.cells.front().config;
  nlohmann::json j = {{"format", "seqsync-sweep-results"},
                      {"version", 1},
                      {"scene", result.results.empty() ? base.scene : result.results.front().scene},
                      {"trials", base.trials},
                      {"seed", base.seed},
                      {"approaches", base.approaches},
                      {"axes", axes},
                      {"cells", cells}};
  if (result.interrupted) j["interrupted"] = true;
  return j;
}

std::string sweep_csv(const SweepResult& result) {
  std::ostringstream csv;
  csv << "cell";
  for (const SweepAxis& a : result.axes) csv << "," << a.parameter;
  csv << ",approach,successes,trials,rate,wilson95_low,wilson95_high,p_vs_sync,early,late,wrong_successor,"
         "async_sync_point,stuck\n";
  for (size_t c = 0; c < result.cells.size(); ++c) {
    const EvalResult& r = result.results[c];
    const std::map<std::string, double> p = versus_sync(r);
    for (const std::string& name : r.config.approaches) {
      const ApproachSummary& s = r.approaches.at(name);
      const auto [lo, hi] = wilson95(s.successes, s.trials);
      csv << c + 1;
      for (const nlohmann::json& v : result.cells[c].values) csv << "," << sweep_value_text(v);
      const auto pv = p.find(name);
      csv << "," << name << "," << s.successes << "," << s.trials << "," << number_text(s.rate()) << ","
          << number_text(lo) << "," << number_text(hi) << "," << (pv == p.end() ? "" : number_text(pv->second)) << ","
          << s.error_cases.early << "," << s.error_cases.late << "," << s.error_cases.wrong_successor << ","
          << s.error_cases.async_sync_point << "," << s.error_cases.stuck << "\n";
    }
  }
  return csv.str();
}

}  // namespace seqsync::eval
