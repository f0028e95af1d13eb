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

// Start offsets, one per flow of `task` (s): each finite, non-negative and at most `limit`, the
// longest the run can last (a flow starting later would never run: reproduce's time limit, replay's
// demonstration). Throws ConfigError "OPTION: flow 'schunk' starts at 1e+09 s, after the run's
// 60 s ...".
void check_start_offsets(const std::vector<double>& offsets, const Task& task, double limit,
                         const std::string& limit_what, const std::string& option);

// --start FLOW=SECONDS entries: per flow of the task its offset (0 where not given), each a number,
// each flow at most once, then checked by check_start_offsets.
std::vector<double> parse_start_offsets(const std::vector<std::string>& entries, const Task& task, double limit,
                                        const std::string& limit_what);

// --num-mps FLOW=K entries: K in [1, 100], each flow at most once.
std::map<std::string, int> parse_num_mps(const std::vector<std::string>& entries, const Task& task);

// A comma-separated list ("sync,implicit"), empty items dropped.
std::vector<std::string> split_list(const std::string& text);

}  // namespace seqsync
