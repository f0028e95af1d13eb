// The higher-level graph of the hierarchical baseline (thesis 5, after Manschitz et al. 2017):
// nodes are the combinations of MPs active together in the demonstrations, edges the observed
// changes of combination. A change may switch one flow or several, exactly as observed.
#pragma once

#include <vector>

#include "seqsync/learn/learner.hpp"

namespace seqsync {

struct CombinationGraph {
  std::vector<std::vector<int>> combinations;  // per node: the MP id of every flow
  std::vector<int> initial_count;              // per node
  std::vector<std::vector<int>> successors;    // per node, by first sight
  // Per node: runs of its combination (stay) and the runs after each change (switch to k).
  std::vector<NodeTrainingData> training;
};

// Builds the combination graph of a labelled set.
CombinationGraph build_combination_graph(const DemoSet& set);

}  // namespace seqsync
