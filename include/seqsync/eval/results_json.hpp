// The JSON of closed-loop results, as the CLI writes them and the Python module returns them
// (docs/formats.md): result.json of a reproduction, the object of `seqsync eval --json`.
#pragma once

#include <nlohmann/json.hpp>

#include "seqsync/eval/evaluate.hpp"
#include "seqsync/eval/reproduce.hpp"

namespace seqsync::eval {

// {"early", "late", "wrong_successor", "async_sync_point", "stuck"}.
nlohmann::json error_cases_json(const ErrorCases& e);

// result.json: {"outcome", "reason", "detail", "time", "switches", "sync_gaps", "error_cases",
// "error_notes", "rejected_steps", "sync_group_violations", "stalled", "sync_events"}.
nlohmann::json run_json(const SkillModel& model, const ReproduceRun& run);

// `seqsync eval --json`: {"scene", "trials", "labels", "seed", "approaches"}.
nlohmann::json eval_json(const EvalResult& result);

// config.json of `eval -o DIR`: everything evaluate() needs to run the same trials again
// (docs/formats.md), scene files by absolute path. Progress and on_run callbacks are not part of it.
nlohmann::json eval_config_json(const EvalConfig& config);
// Reads it back; throws InputError naming `file` and the field.
EvalConfig eval_config_from_json(const std::string& text, const std::string& file);

}  // namespace seqsync::eval
