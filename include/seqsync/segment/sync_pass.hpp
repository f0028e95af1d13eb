// Consistent MP identity across the demonstrations of a set (thesis 6.2): label changes of two
// flows that coincide in time, a consistency measure built on them, and the Segmenter's
// synchronisation-aware second pass, which snaps coincident switches of different flows to one
// sample and gives one physical moment (a coincident switch at similar end points) one pair of MP
// names in every demonstration, so that pairing transitions by name (the Sequencer, the
// synchronisation analysis) can see it.
#pragma once

#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"

namespace seqsync {

struct Segmentation;

// A change of one flow's label: `sample` is the first sample of MP `to`, which follows MP `from`.
struct LabelChange {
  int sample = 0;
  int from = 0, to = 0;
};

// The label changes of one flow in one demonstration (labels: n MP ids), in time order.
std::vector<LabelChange> label_changes(const std::vector<int>& labels);

// Label changes of two flows (flow_a < flow_b) of one demonstration within a window of each other.
struct CoincidentSwitch {
  int demo = 0;
  int flow_a = 0, flow_b = 0;
  LabelChange a, b;
};

// Per demonstration and pair of flows: their label changes at most `window_s` apart in time
// (times of the changes' first samples), matched one to one, nearest pairs first (ties: earlier
// first). `labels[c][m]`: flow c's MP id per sample of demonstration m of `set`. Ordered by
// demonstration, flow pair, then the time of the change of flow_a.
std::vector<CoincidentSwitch> coincident_switches(const DemoSet& set,
                                                  const std::vector<std::vector<std::vector<int>>>& labels,
                                                  double window_s);

// How consistently a labelled set names its MPs across demonstrations.
struct FlowConsistency {
  std::string flow;
  std::vector<std::vector<std::string>> sequences;  // [demo]: the flow's MP names in order, one per run
  int distinct_sequences = 0;                       // different sequences among them
};

// One named pair of coincident switches (same from/to names in both flows) and where it occurs.
struct CoincidentPair {
  std::string flow_a, from_a, to_a;
  std::string flow_b, from_b, to_b;
  std::vector<int> demos;   // demonstrations (indices into the set) in which it coincides, ascending
  double max_offset = 0.0;  // largest |time of a's change - time of b's change| over them (s)
};

struct Consistency {
  double window_s = 0.0;
  std::vector<FlowConsistency> flows;  // in task order
  std::vector<CoincidentPair> pairs;   // most demonstrations first, then by names
  int best_pair_demos = 0;             // demonstrations of the best-supported pair (0: none)
};

// The consistency of `set`'s labels (every demonstration labelled), with coincidence window
// `window_s` (seconds).
Consistency measure_consistency(const DemoSet& set, double window_s);

// The consistency report as JSON text (one serialiser for every front end; fields in
// docs/segmentation.md): {"window": s, "flows": {flow: {"sequences": [[name...]...],
// "distinct_sequences": n}}, "coincident_pairs": [{"a": {"flow", "from", "to"}, "b": {...},
// "demos": [names], "max_offset": s}], "best_pair_demos": n}.
std::string consistency_to_json(const Consistency& consistency, const DemoSet& set);

// The second pass. Defaults: docs/segmentation.md.
struct SyncPassConfig {
  bool enabled = true;
  double window_s = 0.5;         // label changes of two flows at most this far apart coincide
  double goal_tolerance = 0.25;  // same moment: end points within this x the flow's RMS end-point spread
  bool snap = false;             // move both boundaries of a recurring coincident switch to one sample ...
  double snap_window_s = 0.25;   // ... when they are at most this far apart ...
  double min_support = 0.5;      // ... and its names coincide in this fraction of the demonstrations (and >= 2)
};

// Returns an empty string when valid, otherwise what is wrong.
std::string check(const SyncPassConfig& config);

// What the second pass changed.
struct SyncPassReport {
  int coincident = 0;  // coincident switches after the first pass
  int unified = 0;     // coincident switches renamed to the names the same moment has elsewhere
  int snapped = 0;     // coincident switches whose two boundaries were moved to one sample
};

// Runs the second pass on `seg` (a segmentation of `set`): relabels runs of samples, moves
// boundaries, and drops MPs left unused (names renumbered by first appearance, goals relearned
// by the caller: see segment()). Single-flow sets are unchanged.
SyncPassReport sync_pass(const DemoSet& set, Segmentation& seg, const SyncPassConfig& config);

}  // namespace seqsync
