// The JSON of transitions and of a synchronisation analysis (docs/formats.md), built once for the
// CLI (`seqsync sync-points --json`), the model file and the Python module.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/sync/sync_points.hpp"

namespace seqsync {

// T: {"flow", "from" (null for a start), "to", "occurrence": 1}; a repeating transition (a loop)
// has {"repeats": true} instead of "occurrence".
nlohmann::json transition_json(const std::string& flow, const std::optional<std::string>& from, const std::string& to,
                               bool repeats);
nlohmann::json transition_json(const Task& task, const std::vector<SequenceGraph>& graphs, const TransitionId& id);

// The object `seqsync sync-points --json` prints; demo_names[m] names demonstration m.
nlohmann::json sync_analysis_json(const Task& task, const std::vector<SequenceGraph>& graphs,
                                  const SyncAnalysis& analysis, const std::vector<std::string>& demo_names);

}  // namespace seqsync
