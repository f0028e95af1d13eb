// The CLI's per-flow option values, parsed against a task: their forms and messages in one place,
// for every command and for fuzz_options. Each throws ConfigError naming the option
// ("--start: unknown flow 'schuk' (flows: wam, schunk)").
#pragma once

#include <map>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"

namespace seqsync {

// The task's flow names for a message: "wam, schunk".
std::string flow_list(const Task& task);
// The index of flow `name` of `task`; throws ConfigError "OPTION: unknown flow 'x' (flows: ...)".
int flow_named(const Task& task, const std::string& name, const std::string& option);

// --start FLOW=SECONDS entries: per flow of the task its offset (0 where not given), each finite
// and non-negative, each flow at most once.
std::vector<double> parse_start_offsets(const std::vector<std::string>& entries, const Task& task);

// --num-mps FLOW=K entries: K in [1, 100], each flow at most once.
std::map<std::string, int> parse_num_mps(const std::vector<std::string>& entries, const Task& task);

// A comma-separated list ("sync,implicit"), empty items dropped.
std::vector<std::string> split_list(const std::string& text);

}  // namespace seqsync
