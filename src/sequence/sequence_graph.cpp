// Algorithm 1 of the thesis: nodes are MPs, edges the observed label changes; an edge taken
// several times in one demonstration (a loop) is one transition with several occurrences.
#include "seqsync/sequence/sequence_graph.hpp"

#include <algorithm>
#include <map>

#include "seqsync/data/error.hpp"

namespace seqsync {

std::span<const TransitionOccurrence> Transition::in_demo(int m) const {
  const auto first = std::lower_bound(occurrences.begin(), occurrences.end(), m,
                                      [](const TransitionOccurrence& o, int demo) { return o.demo < demo; });
  auto last = first;
  while (last != occurrences.end() && last->demo == m) ++last;
  return {occurrences.data() + (first - occurrences.begin()), static_cast<size_t>(last - first)};
}

double Transition::mean_time() const {
  double s = 0.0;
  for (const auto& o : occurrences) s += o.time;
  return occurrences.empty() ? 0.0 : s / static_cast<double>(occurrences.size());
}

const Transition* SequenceGraph::find(const TransitionId& id) const {
  for (const auto& t : transitions)
    if (t.id == id) return &t;
  return nullptr;
}

std::string SequenceGraph::describe(const TransitionId& id) const {
  return flow_name + ": " + (id.is_start() ? std::string("start") : mp_names[id.from]) + " -> " + mp_names[id.to];
}

std::vector<SequenceGraph> build_sequence_graphs(const DemoSet& set) {
  for (const auto& demo : set.demos) {
    if (!demo.labelled())
      throw InputError(demo.name, 0, "no label columns (label:<flow>): the Sequencer needs labelled demonstrations");
  }
  std::vector<SequenceGraph> graphs;
  for (int c = 0; c < static_cast<int>(set.task.flows.size()); ++c) {
    SequenceGraph g;
    g.flow = c;
    g.flow_name = set.task.flows[c].name;
    g.mp_names = set.mp_names[c];
    g.nodes.resize(g.mp_names.size());
    for (size_t k = 0; k < g.nodes.size(); ++k) g.nodes[k].mp = static_cast<int>(k);
    std::vector<bool> occurs(g.nodes.size(), false);
    std::map<std::pair<int, int>, size_t> index;  // (from, to) -> transitions[i]

    for (int m = 0; m < static_cast<int>(set.demos.size()); ++m) {
      const Demonstration& demo = set.demos[m];
      const std::vector<int>& L = demo.labels[c];
      const int n = demo.num_samples();
      std::map<std::pair<int, int>, int> seen;  // (from, to) -> occurrences in this demo
      int segment_begin = 0;
      int previous_begin = 0;
      int previous_mp = kNoMp;
      g.nodes[L[0]].initial_count++;
      // Walk the label changes; the start is a change from kNoMp at sample 0.
      for (int i = 0; i <= n; ++i) {
        const bool change = i == 0 || i == n || L[i] != L[i - 1];
        if (!change) continue;
        if (i > 0) {
          // The segment [segment_begin, i) of MP L[i-1] ends here.
          const int mp = L[i - 1];
          occurs[mp] = true;
          g.nodes[mp].segments.push_back({m, segment_begin, i});
          // Its entering transition now knows its "after" segment.
          const int occurrence = ++seen[{previous_mp, mp}];
          const auto key = std::make_pair(previous_mp, mp);
          auto it = index.find(key);
          if (it == index.end()) {
            it = index.emplace(key, g.transitions.size()).first;
            g.transitions.push_back({TransitionId{c, previous_mp, mp}, {}});
          }
          Transition& tr = g.transitions[it->second];
          if (occurrence == 1) tr.demonstrations++;
          tr.max_per_demo = std::max(tr.max_per_demo, occurrence);
          TransitionOccurrence occ;
          occ.demo = m;
          occ.sample = segment_begin;
          occ.time = demo.t[segment_begin];
          occ.before = previous_mp == kNoMp ? SampleRange{m, 0, 0} : SampleRange{m, previous_begin, segment_begin};
          occ.after = {m, segment_begin, i};
          tr.occurrences.push_back(occ);
          if (previous_mp != kNoMp) {
            auto& succ = g.nodes[previous_mp].successors;
            if (std::find(succ.begin(), succ.end(), mp) == succ.end()) succ.push_back(mp);
          }
          previous_mp = mp;
          previous_begin = segment_begin;
        }
        segment_begin = i;
      }
    }
    std::stable_sort(g.transitions.begin(), g.transitions.end(), [](const Transition& a, const Transition& b) {
      const double ta = a.mean_time(), tb = b.mean_time();
      if (ta != tb) return ta < tb;
      return a.id < b.id;
    });
    graphs.push_back(std::move(g));
  }
  return graphs;
}

}  // namespace seqsync
