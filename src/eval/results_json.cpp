#include "seqsync/eval/results_json.hpp"

#include <cmath>
#include <filesystem>

#include "seqsync/data/json_field.hpp"
#include "seqsync/data/json_util.hpp"
#include "seqsync/learn/model_json.hpp"
#include "seqsync/learn/skill_model.hpp"
#include "seqsync/sync/sync_json.hpp"

namespace seqsync::eval {

namespace {

// A time of the run in seconds, rounded to the microsecond: the sample times print as 3.01, not
// 3.00999999999989 (a microsecond is far below any control period).
double rounded_time(double s) { return std::isfinite(s) ? std::round(s * 1e6) / 1e6 : s; }

}  // namespace

nlohmann::json error_cases_json(const ErrorCases& e) {
  return {{"early", e.early},
          {"late", e.late},
          {"wrong_successor", e.wrong_successor},
          {"async_sync_point", e.async_sync_point},
          {"stuck", e.stuck}};
}

nlohmann::json run_json(const SkillModel& model, const ReproduceRun& run) {
  nlohmann::json switches = nlohmann::json::array();
  for (const auto& s : run.switches) {
    if (s.from < 0) continue;  // starts are not switches
    const ModelFlow& f = model.flows[s.flow];
    switches.push_back(
        {{"flow", f.name}, {"from", f.nodes[s.from].mp}, {"to", f.nodes[s.to].mp}, {"time", rounded_time(s.time)}});
  }
  nlohmann::json stalled = nlohmann::json::object();
  for (size_t c = 0; c < run.stalled_at.size() && c < model.flows.size(); ++c)
    if (!std::isnan(run.stalled_at[c]))
      stalled[model.flows[c].name] = {{"at", rounded_time(run.stalled_at[c])},
                                      {"since", rounded_time(run.stalled_since[c])}};
  nlohmann::json gaps = nlohmann::json::array();
  for (size_t g = 0; g < run.sync_gaps.size(); ++g)
    gaps.push_back(
        {{"group", g}, {"gap_ticks", run.sync_gaps[g] ? nlohmann::json(*run.sync_gaps[g]) : nlohmann::json(nullptr)}});
  // The sync groups that fired, as `replay --json` prints them.
  nlohmann::json events = nlohmann::json::array();
  for (const SyncEvent& e : run.sync_events) {
    nlohmann::json members = nlohmann::json::array();
    for (const TransitionId& id : model.sync_groups[static_cast<size_t>(e.group)])
      members.push_back(model_transition_json(model, id));
    events.push_back({{"group", e.group}, {"time", rounded_time(e.time)}, {"transitions", members}});
  }
  return {{"outcome", run.outcome.success() ? "success" : "failure"},
          {"reason", run.outcome.success() ? nlohmann::json(nullptr) : nlohmann::json(failure_reason(run))},
          {"detail", run.outcome.detail},
          {"time", rounded_time(run.outcome.time)},
          {"switches", switches},
          {"sync_gaps", gaps},
          {"error_cases", error_cases_json(run.error_cases)},
          {"error_notes", run.error_notes},
          {"rejected_steps", run.rejected_steps},
          {"sync_group_violations", run.sync_group_violations},
          {"stalled", stalled},
          {"sync_events", events}};
}

nlohmann::json eval_json(const EvalResult& result) {
  nlohmann::json approaches = nlohmann::json::object();
  for (const auto& [name, s] : result.approaches) {
    const auto [lo, hi] = wilson95(s.successes, s.trials);
    nlohmann::json failures = nlohmann::json::object();
    for (const auto& [reason, n] : s.failures) failures[reason] = n;
    approaches[name] = {
        {"successes", s.successes},
        {"trials", s.trials},
        {"rate", s.rate()},
        {"wilson95", {lo, hi}},
        {"failures", failures},
        {"error_cases", error_cases_json(s.error_cases)},
        {"sync_gap_ticks", {{"max", s.sync_gap_max}, {"mean", s.sync_gap_mean}, {"missing", s.sync_gaps_missing}}},
        {"sync_group_violations", s.sync_group_violations},
        {"stalled_trials", s.stalled_trials}};
  }
  nlohmann::json j = {{"scene", result.scene},
                      {"trials", result.config.trials},
                      {"labels", result.config.segmented ? "segmented" : "truth"},
                      {"teacher", sim::to_string(result.config.teacher)},
                      {"labelling", result.config.thesis_labelling ? "thesis" : "seqsync"},
                      {"seed", result.config.seed},
                      {"approaches", approaches},
                      {"versus_sync", versus_sync(result)}};
  if (!result.config.faults.empty()) j["faults"] = result.config.faults;
  // Only an interrupted evaluation has these (docs/formats.md): the trials asked for stay in "trials".
  if (result.interrupted) {
    j["interrupted"] = true;
    j["finished_trials"] = result.finished_trials;
  }
  return j;
}

nlohmann::json eval_config_json(const EvalConfig& config) {
  std::error_code ec;
  const bool file = std::filesystem::is_regular_file(config.scene, ec);
  return {{"format", "seqsync-eval-config"},
          {"version", 1},
          {"scene", file ? std::filesystem::absolute(config.scene).string() : config.scene},
          {"trials", config.trials},
          {"approaches", config.approaches},
          {"labels", config.segmented ? "segmented" : "truth"},
          {"teacher", sim::to_string(config.teacher)},
          {"labelling", config.thesis_labelling ? "thesis" : "seqsync"},
          {"demos", config.demos},
          {"seed", config.seed},
          {"noise", config.noise},
          {"max_start_offset", config.max_start_offset},
          {"classifier", to_string(config.classifier)},
          {"faults", config.faults}};
}

EvalConfig eval_config_from_json(const std::string& text, const std::string& file) {
  const nlohmann::json doc = parse_json_text(text, file);
  const JsonField root(doc, file);
  root.check_format("seqsync-eval-config");
  root.allow_only({"format", "version", "scene", "trials", "approaches", "labels", "teacher", "labelling", "demos",
                   "seed", "noise", "max_start_offset", "classifier", "faults"});
  EvalConfig c;
  c.scene = root["scene"].name();
  c.trials = static_cast<int>(root["trials"].integer(1, 100000));
  c.approaches = root["approaches"].names();
  const std::string labels = root["labels"].string();
  if (labels != "truth" && labels != "segmented") root["labels"].fail("expected \"truth\" or \"segmented\"");
  c.segmented = labels == "segmented";
  if (!sim::parse_teacher_kind(root["teacher"].string(), c.teacher)) root["teacher"].fail("unknown teacher");
  const std::string labelling = root["labelling"].string();
  if (labelling != "seqsync" && labelling != "thesis") root["labelling"].fail("expected \"seqsync\" or \"thesis\"");
  c.thesis_labelling = labelling == "thesis";
  c.demos = static_cast<int>(root["demos"].integer(2, 1000));
  const JsonField seed = root["seed"];
  if (!seed.value().is_number_unsigned()) seed.fail("expected a non-negative integer");
  c.seed = seed.value().get<std::uint64_t>();
  c.noise = root["noise"].non_negative();
  c.max_start_offset = root["max_start_offset"].non_negative();
  if (!parse_classifier_type(root["classifier"].string(), c.classifier)) root["classifier"].fail("unknown classifier");
  for (const JsonField& f : root["faults"].items()) c.faults.push_back(f.string());
  if (const std::string s = check(c); !s.empty()) root.fail(s);
  return c;
}

}  // namespace seqsync::eval
