// Why a pair of transitions is (or is not) a synchronisation point: the histogram of its switches'
// start-time differences over the demonstrations with the thresholds of thesis Algorithm 2 drawn,
// as a self-contained SVG.
#pragma once

#include <string>
#include <vector>

#include "seqsync/sync/sync_points.hpp"

namespace seqsync::eval {

// The histogram of pair.occurrences' differences t_a - t_b (s), one count per matched pair of
// switches (bars: class "bar", data-count; bin width config.mean_threshold / 8), with the |mean|
// threshold as lines at -+config.mean_threshold (class "mean-threshold"), the variance threshold as
// a band mean -+ sqrt(config.var_threshold) (class "variance-band"), the observed mean (class
// "mean") and the pair's statistics as text. graphs name the transitions. The <svg> has class
// "sync-histogram" and data-sp "1" for a synchronisation point, else "0".
std::string sync_histogram_svg(const TransitionPair& pair, const std::vector<SequenceGraph>& graphs,
                               const SyncConfig& config);

// The pairs the report draws: every synchronisation point, then the `others` non-SP pairs (flow
// starts aside) with the smallest |mean| (the nearest misses), in analysis order within each part.
std::vector<const TransitionPair*> histogram_pairs(const SyncAnalysis& analysis, int others = 3);

}  // namespace seqsync::eval
