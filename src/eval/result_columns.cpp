#include "seqsync/eval/result_columns.hpp"

#include <algorithm>
#include <cstring>

namespace seqsync::eval {

const std::vector<ResultColumn>& result_columns() {
  // The error cases' words are docs/evaluation.md's table (thesis 3.1).
  static const std::vector<ResultColumn> columns = {
      {"approach", "approach", "approach",
       "the learning approach (sync is the thesis's; docs/evaluation.md lists the others)"},
      {"successes", "success", "successes", "trials whose reproduction reached the scene's goal / trials run"},
      {"rate", "", "rate", "the success rate, successes / trials"},
      {"wilson95", "wilson95", "95% Wilson",
       "the 95% Wilson score interval of the success rate (where the true rate lies, given this many trials)"},
      {"p_vs_sync", "p_vs_sync", "p vs sync (Fisher)",
       "Fisher's exact two-sided p of the approach's successes against sync's: below 0.05, the difference is "
       "unlikely to be chance (- for sync itself)"},
      {"early", "early", "early",
       "error case, summed over the trials: a flow switched before the teacher's condition for that transition "
       "held (strict: also counts harmless switches slightly ahead of it, so a success can have some)"},
      {"late", "late", "late",
       "error case: the condition held more than 1 s longer than the teacher's longest wait for that step (or to "
       "the end of a failed run) without a switch"},
      {"wrong_successor", "wrong", "wrong successor",
       "error case: a flow switched to another MP than the demonstrated successor"},
      {"async_sync_point", "async", "async SP",
       "error case: the members of a ground-truth synchronisation point switched on different ticks"},
      {"stuck", "stuck", "stuck", "error case: a flow stayed in an MP to the end because another flow switched early"},
      {"sync_gap_max", "", "max sync gap (ticks)",
       "the largest tick difference between the switches of a ground-truth synchronisation point's members over "
       "the trials (0: always together); \"missing\": times a member never switched"},
      {"failures", "failures", "failures",
       "the failed trials by reason (dropped_on_floor, timeout, order_violated, ...)"},
  };
  return columns;
}

std::string result_columns_text() {
  size_t width = 0;
  for (const ResultColumn& c : result_columns()) width = std::max(width, std::strlen(c.table));
  std::string out;
  for (const ResultColumn& c : result_columns()) {
    if (*c.table == '\0') continue;
    const bool renamed = std::strcmp(c.id, c.table) != 0;  // JSON and trials.csv use the id
    out += "  " + std::string(c.table) + std::string(width - std::strlen(c.table) + 2, ' ') + c.description +
           (renamed ? std::string(" (JSON: ") + c.id + ")" : std::string()) + "\n";
  }
  return out;
}

}  // namespace seqsync::eval
