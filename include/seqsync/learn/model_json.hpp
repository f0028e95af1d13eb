// The JSON of a model's transitions, shared by the model file and the outputs that name them
// (replay --json, a run's result.json): T of docs/formats.md.
#pragma once

#include <nlohmann/json.hpp>

#include "seqsync/learn/skill_model.hpp"

namespace seqsync {

// {"flow", "from" (null for the flow's start), "to"[, "repeats"]} of transition `id` of `model`.
nlohmann::json model_transition_json(const SkillModel& model, const TransitionId& id);

}  // namespace seqsync
