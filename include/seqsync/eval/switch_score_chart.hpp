// The classifier's confidence over one run: per flow, the switch score of its active MP's
// classifier at every tick (learn/switch_score.hpp), as a self-contained SVG.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace seqsync::eval {

struct ScoreRow {
  std::string flow;
  std::vector<double> score;         // per tick, in [0, 1]; NaN: no classifier (not drawn)
  std::vector<double> switch_times;  // s: the flow's switches (marked, class "switch")
};

// t: tick times (s), one per score of every row. One panel per row, score 0 to 1 with the decision
// boundary 0.5 dashed; the scores as polylines (class "switch-score", data-flow), broken where NaN.
// t_end: the axis's end (s) to share with the activation charts (NaN: the last tick). The <svg>
// (class "switch-score-chart") carries data-t0 and data-t1.
std::string switch_score_svg(const std::vector<double>& t, const std::vector<ScoreRow>& rows,
                             const std::string& title = "", double t_end = std::numeric_limits<double>::quiet_NaN());

}  // namespace seqsync::eval
