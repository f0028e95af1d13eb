// The Sequencer (thesis Algorithm 1): one sequence graph per flow, built from labelled
// demonstrations. Nodes are the MPs of the flow; edges are observed changes of label; every
// transition keeps, per demonstration, its time and the samples before and after it.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"

namespace seqsync {

inline constexpr int kNoMp = -1;  // "from" of a flow's start

// A transition: the edge (flow, from MP, to MP). A change from X to Y that happens several times in
// one demonstration (a loop) is one transition with several occurrences in that demonstration. A
// flow's start is the transition (flow, kNoMp, first MP).
struct TransitionId {
  int flow = 0;
  int from = kNoMp;  // MP id in the flow, kNoMp for the start
  int to = 0;

  bool is_start() const { return from == kNoMp; }
  friend bool operator==(const TransitionId&, const TransitionId&) = default;
  friend auto operator<=>(const TransitionId&, const TransitionId&) = default;
};

// Samples [begin, end) of one demonstration.
struct SampleRange {
  int demo = 0;
  int begin = 0;
  int end = 0;
  int size() const { return end - begin; }
  friend bool operator==(const SampleRange&, const SampleRange&) = default;
};

// One occurrence of a transition in one demonstration.
struct TransitionOccurrence {
  int demo = 0;
  double time = 0.0;   // t of the first sample with the new label
  int sample = 0;      // index of that sample
  SampleRange before;  // the segment of the MP before (empty for a start)
  SampleRange after;   // the segment of the MP after
};

struct Transition {
  TransitionId id;
  std::vector<TransitionOccurrence> occurrences;  // by demo, then time
  int demonstrations = 0;                         // demonstrations with at least one occurrence
  int max_per_demo = 0;                           // the most occurrences in one demonstration

  // A loop: taken more than once in some demonstration.
  bool repeats() const { return max_per_demo > 1; }
  // The occurrences in demonstration m, in time order (empty when it does not occur there).
  std::span<const TransitionOccurrence> in_demo(int m) const;
  // Mean time over all occurrences.
  double mean_time() const;
};

// A node: one MP of the flow, with every segment where it was active.
struct SequenceNode {
  int mp = 0;
  int initial_count = 0;              // demonstrations that start in this MP
  std::vector<int> successors;        // MP ids reachable by one observed change, by first sight
  std::vector<SampleRange> segments;  // all segments of this MP, in demo then time order
};

struct SequenceGraph {
  int flow = 0;
  std::string flow_name;
  std::vector<std::string> mp_names;  // MP id -> name (the DemoSet's)
  std::vector<SequenceNode> nodes;    // indexed by MP id (only MPs that occur in labels)
  // All transitions (flow starts included), ordered by mean time, then id.
  std::vector<Transition> transitions;

  const Transition* find(const TransitionId& id) const;
  // Human-readable "flow: from -> to" (from "start" for a start).
  std::string describe(const TransitionId& id) const;
};

// Builds one graph per flow (task order). Requires a labelled set (throws InputError otherwise).
std::vector<SequenceGraph> build_sequence_graphs(const DemoSet& set);

}  // namespace seqsync
