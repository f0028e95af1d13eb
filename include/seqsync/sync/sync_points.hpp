// Synchronisation points (thesis Algorithm 2): pairs of transitions in different flows whose
// start-time differences over the demonstrations have a small |mean| and a small variance,
// chained into sync groups (thesis 6.6) that the Learner trains, and the Executor switches, jointly.
#pragma once

#include <string>
#include <vector>

#include "seqsync/sequence/sequence_graph.hpp"

namespace seqsync {

struct SyncConfig {
  double mean_threshold = 0.5;  // s: |mean(t_a - t_b)| must be below
  double var_threshold = 0.3;   // s^2: sample variance (M-1) of t_a - t_b must be below
};

// Returns an empty string when valid, otherwise what is wrong.
std::string check(const SyncConfig& config);

// One compared pair: a's flow comes before b's flow in task.json.
struct TransitionPair {
  TransitionId a, b;
  double mean = 0.0;      // s
  double variance = 0.0;  // s^2
  bool sync = false;      // accepted as a synchronisation point
};

struct SkippedTransition {
  TransitionId transition;
  int occurs_in = 0;  // number of demonstrations it occurs in
  std::string reason;
};

struct SyncAnalysis {
  int demonstrations = 0;
  SyncConfig config;
  std::vector<TransitionPair> pairs;  // by a's flow, then a's time, then b's flow, b's time
  std::vector<std::pair<TransitionId, TransitionId>> sync_points;
  // Connected components of the SPs; each member in a different flow, sorted by flow.
  std::vector<std::vector<TransitionId>> groups;
  std::vector<SkippedTransition> skipped;

  // Index of the group holding `t`, or -1.
  int group_of(const TransitionId& t) const;
};

// The thesis's tables 5.1/5.2 for flows fa < fb: rows are fa's transitions (by the MP entered),
// columns fb's; cell(r, c) is the compared pair, nullptr where none.
struct SyncMatrix {
  std::vector<TransitionId> rows, cols;
  std::vector<const TransitionPair*> cells;  // rows.size() x cols.size(), row-major
  const TransitionPair* cell(size_t r, size_t c) const { return cells[r * cols.size() + c]; }
};
SyncMatrix sync_matrix(const SyncAnalysis& analysis, int fa, int fb);
// A row or column heading: the MP entered, with "#k" for a repeated occurrence.
std::string entered_label(const SequenceGraph& g, const TransitionId& id);

// Compares every pair of transitions of different flows that occur in every demonstration.
// Needs at least two demonstrations (throws InputError otherwise; `where` names the input).
SyncAnalysis find_sync_points(const std::vector<SequenceGraph>& graphs, int num_demos,
                              const SyncConfig& config, const std::string& where = "");

}  // namespace seqsync
