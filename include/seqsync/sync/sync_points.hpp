// Synchronisation points (thesis Algorithm 2): pairs of transitions in different flows whose
// start-time differences over the demonstrations have a small |mean| and a small variance,
// chained into sync groups (thesis 6.6) that the Learner trains, and the Executor switches, jointly.
//
// Beyond the thesis (docs/synchronisation.md): a transition is an edge, so a loop is one transition
// with several occurrences per demonstration, matched one to one with the other flow's nearest
// occurrences; a pair needs to be matched in a fraction `min_support` of the demonstrations, not in
// all; the entries into one MP from alternative predecessors (an optional MP before it) are pooled;
// and the thresholds can be chosen from the data's own tempo.
#pragma once

#include <string>
#include <vector>

#include "seqsync/sequence/sequence_graph.hpp"

namespace seqsync {

enum class ThresholdMethod {
  fixed,  // mean_threshold and var_threshold as given
  auto_,  // from the set's tempo (auto_thresholds)
};
const char* to_string(ThresholdMethod m);
bool parse_threshold_method(const std::string& s, ThresholdMethod& out);

struct SyncConfig {
  double mean_threshold = 0.5;  // s: |mean(t_a - t_b)| must be below
  double var_threshold = 0.3;   // s^2: sample variance (N-1) of t_a - t_b must be below
  // Fraction of the demonstrations in which the pair must be matched, in (0, 1]; at least two
  // demonstrations always. 1 is the thesis's every-demonstration rule.
  double min_support = 0.5;
  ThresholdMethod method = ThresholdMethod::fixed;
  // s: an order constraint's later transition starts at least this long after the earlier one in
  // every demonstration that has both (find_order_constraints).
  double order_min_lag = 0.1;
};

// Returns an empty string when valid, otherwise what is wrong.
std::string check(const SyncConfig& config);

// The scale-free threshold rule (docs/synchronisation.md): with tempo T, the median duration of an
// MP (a segment that ends in a transition), |mean| < T / 8 and variance < (T / 4)^2.
struct AutoThresholds {
  double mean = 0.0;      // s
  double variance = 0.0;  // s^2
};
AutoThresholds auto_thresholds(double tempo);
// The median duration of the segments of every flow that end in a transition (s); 0 when none does.
double set_tempo(const std::vector<SequenceGraph>& graphs);

// One matched pair of switches: demonstration `demo`, a's switch at `a`, b's at `b` (s).
struct MatchedSwitch {
  int demo = 0;
  double a = 0.0, b = 0.0;
  int a_sample = 0, b_sample = 0;
};

// Statistics of matched switch pairs.
struct PairStatistics {
  double mean = 0.0;       // s, mean of t_a - t_b
  double variance = 0.0;   // s^2, sample variance (N-1); 0 for a single pair
  double support = 0.0;    // fraction of the demonstrations with at least one matched pair
  int matched = 0;         // N: matched pairs over all demonstrations
  int demonstrations = 0;  // demonstrations with at least one matched pair
  bool sync = false;       // the entries pass the thresholds: this pair joins their group
};

// One compared pair: a's flow comes before b's flow in task.json.
struct TransitionPair {
  TransitionId a, b;
  double mean = 0.0;                       // s
  double variance = 0.0;                   // s^2
  double support = 0.0;                    // fraction of demonstrations in which the pair was matched
  std::vector<MatchedSwitch> occurrences;  // by demonstration, then time
  // When a or b enters an MP that other edges of its flow enter too (alternative predecessors),
  // the entries are matched as one and these are the entries' statistics, which decide. Without
  // alternatives they equal the pair's own.
  bool pooled = false;
  PairStatistics entry;
  // A synchronisation point: one per pair of entries that passes (entry.sync), the edge pair of
  // the main path (its MPs before the switch occur in the most demonstrations). The entries'
  // other edge pairs with matched switches (entry.sync, !sync) join the same group.
  bool sync = false;
};

struct SkippedTransition {
  TransitionId transition;
  int occurs_in = 0;  // number of demonstrations it occurs in
  std::string reason;
};

// The occurrences of a sync group's members that switch together: one joint switch.
struct JointSwitch {
  int demo = 0;
  std::vector<std::pair<TransitionId, int>> members;  // (member, its occurrence's first sample)
};

// An order constraint (thesis 6.4): two transitions of different flows, not synchronised, that
// happen in the same order, `after` at least SyncConfig::order_min_lag after `before`, in every
// demonstration that has both (and in at least min_support of them, and two), and that the flows'
// own order and the synchronisation points do not already imply.
struct OrderConstraint {
  TransitionId before, after;
  double min_lag = 0.0;    // s: the smallest start difference observed
  double support = 0.0;    // fraction of the demonstrations that have both
  int demonstrations = 0;  // how many
};

struct SyncAnalysis {
  int demonstrations = 0;
  SyncConfig config;                  // with the thresholds used (chosen ones for ThresholdMethod::auto_)
  double tempo = 0.0;                 // s: set_tempo(), the base of auto thresholds
  std::vector<TransitionPair> pairs;  // by a's flow, then a's time, then b's flow, b's time
  std::vector<std::pair<TransitionId, TransitionId>> sync_points;  // in pairs order
  // Connected components of the SPs, sorted by flow then id. Two members of one flow are
  // alternative entries into one MP (never both in one joint switch).
  std::vector<std::vector<TransitionId>> groups;
  // Per group: its joint switches, by demonstration then time.
  std::vector<std::vector<JointSwitch>> joint_switches;
  std::vector<SkippedTransition> skipped;
  // By the earlier transition's flow and mean time, then the later one's.
  std::vector<OrderConstraint> order_constraints;

  // Index of the group holding `t`, or -1.
  int group_of(const TransitionId& t) const;
  // The joint switch of group g holding member `t`'s occurrence at `sample` of `demo`, or nullptr.
  const JointSwitch* joint_switch(int g, const TransitionId& t, int demo, int sample) const;
  const TransitionPair* find(const TransitionId& a, const TransitionId& b) const;
};

// The thesis's tables 5.1/5.2 for flows fa < fb: rows are fa's transitions (by the MP entered),
// columns fb's; cell(r, c) is the compared pair, nullptr where none.
struct SyncMatrix {
  std::vector<TransitionId> rows, cols;
  std::vector<const TransitionPair*> cells;  // rows.size() x cols.size(), row-major
  const TransitionPair* cell(size_t r, size_t c) const { return cells[r * cols.size() + c]; }
};
SyncMatrix sync_matrix(const SyncAnalysis& analysis, int fa, int fb);
// A row or column heading: "<from>><to>" where the MP is entered from more than one MP, else the
// MP entered.
std::string entered_label(const SequenceGraph& g, const TransitionId& id);

// Matches occurrence times a (sorted) with b (sorted) one to one, nearest in time first (ties: the
// earlier a, then the earlier b); returns index pairs (i into a, j into b) sorted by i.
std::vector<std::pair<int, int>> match_nearest(const std::vector<double>& a, const std::vector<double>& b);

// The order constraints of `analysis` (its sync groups set) over non-repeating transitions that are
// not flow starts. The flows' own order and the sync groups (their members switch together) are
// the structure: a consistent order that a chain of those and of other constraints implies is not
// reported (a transitive reduction).
std::vector<OrderConstraint> find_order_constraints(const std::vector<SequenceGraph>& graphs, int num_demos,
                                                    const SyncAnalysis& analysis);

// The analysis compares transitions pairwise, so its size is a product of counts. These limits
// (docs/formats.md, "Limits") refuse, before anything is allocated, sets whose analysis would not
// fit: more transitions (graph edges, all flows together) than kMaxSyncTransitions, or more matched
// pairs of switches than kMaxMatchedSwitches (32 bytes each). Real tasks are far below both; a label
// that changes every sample reaches them.
inline constexpr int kMaxSyncTransitions = 1000;
inline constexpr long long kMaxMatchedSwitches = 10000000;

// Compares every pair of transitions of different flows that occur in at least min_support of
// the demonstrations (and in two). Needs at least two demonstrations (throws InputError otherwise;
// `where` names the input); throws ConfigError when `config` fails check(), InputError naming
// `where` and the limit when the set exceeds one of the limits above.
SyncAnalysis find_sync_points(const std::vector<SequenceGraph>& graphs, int num_demos, const SyncConfig& config,
                              const std::string& where = "");

}  // namespace seqsync
