#include "seqsync/learn/hierarchy.hpp"

#include <algorithm>
#include <map>

namespace seqsync {

CombinationGraph build_combination_graph(const DemoSet& set) {
  CombinationGraph g;
  std::map<std::vector<int>, int> index;
  const size_t flows = set.task.flows.size();
  auto node_of = [&](const std::vector<int>& combination) {
    auto it = index.find(combination);
    if (it != index.end()) return it->second;
    const int id = static_cast<int>(g.combinations.size());
    index.emplace(combination, id);
    g.combinations.push_back(combination);
    g.initial_count.push_back(0);
    g.successors.emplace_back();
    g.training.emplace_back();
    return id;
  };
  for (int m = 0; m < static_cast<int>(set.demos.size()); ++m) {
    const Demonstration& d = set.demos[m];
    std::vector<int> combination(flows);
    // Runs of constant combination: [begin, end) with node id.
    struct Run {
      int node, begin, end;
    };
    std::vector<Run> runs;
    for (int i = 0; i < d.num_samples(); ++i) {
      for (size_t c = 0; c < flows; ++c) combination[c] = d.labels[c][i];
      const int node = node_of(combination);
      if (runs.empty() || runs.back().node != node)
        runs.push_back({node, i, i + 1});
      else
        runs.back().end = i + 1;
    }
    g.initial_count[runs.front().node]++;
    for (size_t r = 0; r < runs.size(); ++r) {
      NodeTrainingData& data = g.training[runs[r].node];
      data.ranges.push_back({m, runs[r].begin, runs[r].end});
      data.classes.push_back(kStay);
      if (r + 1 == runs.size()) continue;
      auto& succ = g.successors[runs[r].node];
      const int next = runs[r + 1].node;
      if (std::find(succ.begin(), succ.end(), next) == succ.end()) succ.push_back(next);
      const int k = 1 + static_cast<int>(std::find(succ.begin(), succ.end(), next) - succ.begin());
      data.ranges.push_back({m, runs[r + 1].begin, runs[r + 1].end});
      data.classes.push_back(k);
    }
  }
  return g;
}

}  // namespace seqsync
