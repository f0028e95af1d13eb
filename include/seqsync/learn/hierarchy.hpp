// The higher-level graphs of the two hierarchical baselines (thesis 5, after Manschitz et al. 2017).
//   phases (approach hierarchical): a phase is a stretch of a demonstration over which the task's
//     contact features keep one value (a grasp or a release begins a new one); within a phase
//     every flow runs its own concurrent sequence graph.
//   combinations (approach combination): the combinations of MPs active together; a change may
//     switch one flow or several, exactly as observed.
// Both graphs have one node per phase or combination and one edge per observed change.
#pragma once

#include <vector>

#include "seqsync/learn/learner.hpp"

namespace seqsync {

// What the two higher-level graphs share: per node, how many demonstrations start in it, its
// successors (by first sight) and its classifier's training data: every run of the node (stay)
// and the run after each change (switch to k, the k-th successor).
struct HigherLevelGraph {
  std::vector<int> initial_count;
  std::vector<std::vector<int>> successors;
  std::vector<NodeTrainingData> training;

  // One maximal run of a node in a demonstration: samples [begin, end).
  struct Run {
    int node, begin, end;
  };
  // Adds a node; returns its index.
  int add_node();
  // Adds the runs of demonstration `demo`, in time order, covering it.
  void add_runs(int demo, const std::vector<Run>& runs);
};

struct CombinationGraph : HigherLevelGraph {
  std::vector<std::vector<int>> combinations;  // per node: the MP id of every flow
};

// Builds the combination graph of a labelled set.
CombinationGraph build_combination_graph(const DemoSet& set);

// ---- phases ----

// Contact stretches shorter than this merge into the one before (the first into the one after):
// a contact that flickers while a hand settles on an object does not begin a phase.
inline constexpr double kMinPhaseDuration = 0.1;  // s

// One stretch of a demonstration with one contact value vector: samples [begin, end).
struct ContactStretch {
  std::vector<int> contacts;  // per contact feature: 1 when the value is above 0.5, else 0
  int begin = 0, end = 0;
};

// The contact stretches of a demonstration (covering it, in time order), after merging those
// shorter than `min_samples`. `contacts`: the feature indices (contact_features()). Without
// contact features the whole demonstration is one stretch.
std::vector<ContactStretch> contact_stretches(const Demonstration& demo, const std::vector<int>& contacts,
                                              int min_samples);

// A phase of the phase graph. Phases are matched across demonstrations by their contact values
// and visit (the how-many-th stretch with these values in its demonstration): the release at the
// end of a task is another phase than the approach at its start, though both touch nothing.
struct Phase {
  std::vector<int> contacts;  // per contact feature: 0 or 1
  int visit = 0;
  std::vector<SampleRange> stretches;  // one per demonstration that has the phase
  // Per flow: the MP it was in when the phase began, in the most demonstrations (ties: lowest id).
  std::vector<int> entry;
  // Per flow: the MPs it ran during the phase, ascending id.
  std::vector<std::vector<int>> mps;
};

struct PhaseGraph : HigherLevelGraph {
  std::vector<Phase> phases;
};

// Builds the phase graph of a labelled set; stretches shorter than kMinPhaseDuration merge.
PhaseGraph build_phase_graph(const DemoSet& set);

// A flow node's lower-level classifier data within a phase: `data` (node_training_data() of MP
// `node`) cut to the phase's stretches. A switch whose next MP begins outside the phase is left
// to the higher level (the flow stays until the phase changes). `successors`: the node's
// successors entered within the phase, in the node's order; classes are renumbered to them.
struct PhaseNodeData {
  std::vector<int> successors;
  NodeTrainingData training;
};
PhaseNodeData phase_node_data(const NodeTrainingData& data, const SequenceNode& node, const Phase& phase);

}  // namespace seqsync
