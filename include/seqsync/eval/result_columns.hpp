// What every column of the evaluation's results means: one table, read by the report's legend
// (eval/report.hpp), `seqsync eval`'s table and its --help, so the words are written once (and
// match docs/evaluation.md's definitions).
#pragma once

#include <string>
#include <vector>

namespace seqsync::eval {

struct ResultColumn {
  const char* id;           // the JSON / trials.csv name ("wrong_successor"), or the column's own
  const char* table;        // its heading in `seqsync eval`'s table ("wrong"); "" when not there
  const char* report;       // its heading in the report's table ("wrong successor"); "" when not there
  const char* description;  // one sentence: what it counts or measures
};

// The columns, in the report's order (approach, successes, rate, wilson95, p_vs_sync, the five
// error cases, max sync gap, failures).
const std::vector<ResultColumn>& result_columns();

// "  HEADING  description" lines of the columns that have a `table` heading: the legend of `seqsync
// eval`'s table (its --help and the lines under the table).
std::string result_columns_text();

}  // namespace seqsync::eval
