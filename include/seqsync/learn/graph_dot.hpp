// The sequence graphs of a model as Graphviz DOT: one cluster per flow, sync groups as dashed
// red links between the MPs their members enter, and (hierarchical, combination) one cluster for
// the higher-level graph of phases or combinations.
#pragma once

#include <string>

#include "seqsync/learn/skill_model.hpp"

namespace seqsync {

// flow: only this flow ("" for all; the caller checks that it exists).
std::string graph_dot(const SkillModel& model, const std::string& flow = "");

}  // namespace seqsync
