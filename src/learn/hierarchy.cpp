#include "seqsync/learn/hierarchy.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace seqsync {

int HigherLevelGraph::add_node() {
  initial_count.push_back(0);
  successors.emplace_back();
  training.emplace_back();
  return static_cast<int>(initial_count.size()) - 1;
}

void HigherLevelGraph::add_runs(int demo, const std::vector<Run>& runs) {
  if (runs.empty()) return;
  initial_count[runs.front().node]++;
  for (size_t r = 0; r < runs.size(); ++r) {
    NodeTrainingData& data = training[runs[r].node];
    data.ranges.push_back({demo, runs[r].begin, runs[r].end});
    data.classes.push_back(kStay);
    if (r + 1 == runs.size()) continue;
    auto& succ = successors[runs[r].node];
    const int next = runs[r + 1].node;
    if (std::find(succ.begin(), succ.end(), next) == succ.end()) succ.push_back(next);
    const int k = 1 + static_cast<int>(std::find(succ.begin(), succ.end(), next) - succ.begin());
    data.ranges.push_back({demo, runs[r + 1].begin, runs[r + 1].end});
    data.classes.push_back(k);
  }
}

CombinationGraph build_combination_graph(const DemoSet& set) {
  CombinationGraph g;
  std::map<std::vector<int>, int> index;
  const size_t flows = set.task.flows.size();
  auto node_of = [&](const std::vector<int>& combination) {
    auto it = index.find(combination);
    if (it != index.end()) return it->second;
    const int id = g.add_node();
    index.emplace(combination, id);
    g.combinations.push_back(combination);
    return id;
  };
  for (int m = 0; m < static_cast<int>(set.demos.size()); ++m) {
    const Demonstration& d = set.demos[m];
    std::vector<int> combination(flows);
    std::vector<HigherLevelGraph::Run> runs;  // runs of constant combination
    for (int i = 0; i < d.num_samples(); ++i) {
      for (size_t c = 0; c < flows; ++c) combination[c] = d.labels[c][i];
      const int node = node_of(combination);
      if (runs.empty() || runs.back().node != node)
        runs.push_back({node, i, i + 1});
      else
        runs.back().end = i + 1;
    }
    g.add_runs(m, runs);
  }
  return g;
}

// ---- phases ----

std::vector<ContactStretch> contact_stretches(const Demonstration& demo, const std::vector<int>& contacts,
                                              int min_samples) {
  std::vector<ContactStretch> raw;
  std::vector<int> value(contacts.size());
  for (int i = 0; i < demo.num_samples(); ++i) {
    for (size_t k = 0; k < contacts.size(); ++k) value[k] = demo.F(contacts[k], i) > 0.5 ? 1 : 0;
    if (raw.empty() || raw.back().contacts != value)
      raw.push_back({value, i, i + 1});
    else
      raw.back().end = i + 1;
  }
  // A short stretch joins the one before it; stretches that then touch with equal values join.
  std::vector<ContactStretch> out;
  for (ContactStretch& s : raw) {
    if (!out.empty() && (s.end - s.begin < min_samples || out.back().contacts == s.contacts))
      out.back().end = s.end;
    else
      out.push_back(std::move(s));
  }
  // A short first stretch has none before it: it joins the second.
  if (out.size() >= 2 && out[0].end - out[0].begin < min_samples) {
    out[1].begin = out[0].begin;
    out.erase(out.begin());
  }
  return out;
}

PhaseGraph build_phase_graph(const DemoSet& set) {
  PhaseGraph g;
  const std::vector<int> contacts = contact_features(set.task);
  const size_t flows = set.task.flows.size();
  const int min_samples = std::max(1, static_cast<int>(std::ceil(kMinPhaseDuration * set.task.rate_hz - 1e-9)));
  std::map<std::pair<std::vector<int>, int>, int> index;  // (contacts, visit) -> phase
  // entries[p][c][mp]: demonstrations in which flow c entered phase p in MP mp.
  std::vector<std::vector<std::map<int, int>>> entries;
  for (int m = 0; m < static_cast<int>(set.demos.size()); ++m) {
    const Demonstration& d = set.demos[m];
    std::map<std::vector<int>, int> visits;
    std::vector<HigherLevelGraph::Run> runs;
    for (const ContactStretch& s : contact_stretches(d, contacts, min_samples)) {
      const int visit = visits[s.contacts]++;
      auto [it, added] = index.emplace(std::make_pair(s.contacts, visit), 0);
      if (added) {
        it->second = g.add_node();
        Phase phase;
        phase.contacts = s.contacts;
        phase.visit = visit;
        phase.mps.resize(flows);
        g.phases.push_back(std::move(phase));
        entries.emplace_back(flows);
      }
      const int p = it->second;
      Phase& phase = g.phases[p];
      phase.stretches.push_back({m, s.begin, s.end});
      for (size_t c = 0; c < flows; ++c) {
        entries[p][c][d.labels[c][s.begin]]++;
        for (int i = s.begin; i < s.end; ++i) phase.mps[c].push_back(d.labels[c][i]);
        std::sort(phase.mps[c].begin(), phase.mps[c].end());
        phase.mps[c].erase(std::unique(phase.mps[c].begin(), phase.mps[c].end()), phase.mps[c].end());
      }
      runs.push_back({p, s.begin, s.end});
    }
    g.add_runs(m, runs);
  }
  for (size_t p = 0; p < g.phases.size(); ++p) {
    g.phases[p].entry.assign(flows, 0);
    for (size_t c = 0; c < flows; ++c) {
      int best = -1;
      for (const auto& [mp, count] : entries[p][c])  // ascending mp: ties keep the lowest
        if (best < 0 || count > entries[p][c].at(best)) best = mp;
      g.phases[p].entry[c] = best;
    }
  }
  return g;
}

PhaseNodeData phase_node_data(const NodeTrainingData& data, const SequenceNode& node, const Phase& phase) {
  PhaseNodeData out;
  std::vector<int> successor_of;  // per kept range: its successor MP, -1 for stay
  NodeTrainingData kept;
  for (size_t r = 0; r < data.ranges.size(); ++r) {
    const SampleRange& range = data.ranges[r];
    const auto stretch = std::find_if(phase.stretches.begin(), phase.stretches.end(),
                                      [&](const SampleRange& s) { return s.demo == range.demo; });
    if (stretch == phase.stretches.end()) continue;
    const bool is_switch = data.classes[r] != kStay;
    // A switch belongs to the phase when the flow enters the next MP inside it.
    if (is_switch && (range.begin < stretch->begin || range.begin >= stretch->end)) continue;
    const SampleRange cut{range.demo, std::max(range.begin, stretch->begin), std::min(range.end, stretch->end)};
    if (cut.size() <= 0) continue;
    kept.ranges.push_back(cut);
    kept.classes.push_back(data.classes[r]);
    kept.quiet_head.push_back(r < data.quiet_head.size() ? data.quiet_head[r] : 0);
    const int to = is_switch ? node.successors[static_cast<size_t>(data.classes[r] - 1)] : -1;
    successor_of.push_back(to);
  }
  for (int s : node.successors)
    if (std::find(successor_of.begin(), successor_of.end(), s) != successor_of.end()) out.successors.push_back(s);
  for (size_t r = 0; r < kept.classes.size(); ++r) {
    if (successor_of[r] < 0) continue;
    kept.classes[r] = 1 + static_cast<int>(std::find(out.successors.begin(), out.successors.end(), successor_of[r]) -
                                           out.successors.begin());
  }
  out.training = std::move(kept);
  return out;
}

}  // namespace seqsync
