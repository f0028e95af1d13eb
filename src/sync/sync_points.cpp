// Algorithm 2 of the thesis, implementing its intent: |mean| against the mean threshold, the
// sample variance against the variance threshold, transition b read from the other flow's graph.
#include "seqsync/sync/sync_points.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "seqsync/data/error.hpp"

namespace seqsync {

std::string check(const SyncConfig& config) {
  if (!(config.mean_threshold > 0.0) || !std::isfinite(config.mean_threshold))
    return "mean threshold must be a positive number of seconds";
  if (!(config.var_threshold > 0.0) || !std::isfinite(config.var_threshold))
    return "variance threshold must be a positive number of s^2";
  return "";
}

SyncMatrix sync_matrix(const SyncAnalysis& an, int fa, int fb) {
  SyncMatrix m;
  for (const auto& p : an.pairs) {
    if (p.a.flow != fa || p.b.flow != fb) continue;
    if (std::find(m.rows.begin(), m.rows.end(), p.a) == m.rows.end()) m.rows.push_back(p.a);
    if (std::find(m.cols.begin(), m.cols.end(), p.b) == m.cols.end()) m.cols.push_back(p.b);
  }
  m.cells.assign(m.rows.size() * m.cols.size(), nullptr);
  for (const auto& p : an.pairs) {
    if (p.a.flow != fa || p.b.flow != fb) continue;
    const size_t r = static_cast<size_t>(std::find(m.rows.begin(), m.rows.end(), p.a) - m.rows.begin());
    const size_t c = static_cast<size_t>(std::find(m.cols.begin(), m.cols.end(), p.b) - m.cols.begin());
    m.cells[r * m.cols.size() + c] = &p;
  }
  return m;
}

std::string entered_label(const SequenceGraph& g, const TransitionId& id) {
  std::string s = g.mp_names[id.to];
  if (!id.is_start() && id.occurrence > 1) s += "#" + std::to_string(id.occurrence);
  return s;
}

int SyncAnalysis::group_of(const TransitionId& t) const {
  for (size_t g = 0; g < groups.size(); ++g)
    if (std::find(groups[g].begin(), groups[g].end(), t) != groups[g].end()) return static_cast<int>(g);
  return -1;
}

namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int root(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(int a, int b) {
    a = root(a), b = root(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace

SyncAnalysis find_sync_points(const std::vector<SequenceGraph>& graphs, int num_demos,
                              const SyncConfig& config, const std::string& where) {
  if (const std::string problem = check(config); !problem.empty()) throw InputError(where, 0, problem);
  if (num_demos < 2) {
    throw InputError(where, 0, "synchronisation points need at least two demonstrations, found " +
                                   std::to_string(num_demos));
  }
  SyncAnalysis out;
  out.demonstrations = num_demos;
  out.config = config;

  // Transitions that occur in every demonstration take part; the others are reported.
  std::vector<const Transition*> complete;
  std::vector<int> flow_of;
  for (const auto& g : graphs) {
    for (const auto& t : g.transitions) {
      const int k = static_cast<int>(t.occurrences.size());
      if (k == num_demos) {
        complete.push_back(&t);
      } else {
        out.skipped.push_back({t.id, k, "occurs in " + std::to_string(k) + " of " + std::to_string(num_demos) +
                                             " demonstrations"});
      }
    }
  }

  // Compare every pair of transitions of different flows (graphs are in task order and their
  // transitions in time order, so pairs come out in the documented order).
  const int T = static_cast<int>(complete.size());
  UnionFind components(T);
  std::vector<std::pair<int, int>> sp_index;
  for (int i = 0; i < T; ++i) {
    for (int j = 0; j < T; ++j) {
      const Transition& a = *complete[i];
      const Transition& b = *complete[j];
      if (a.id.flow >= b.id.flow) continue;
      double mean = 0.0;
      for (int m = 0; m < num_demos; ++m) mean += a.in_demo(m)->time - b.in_demo(m)->time;
      mean /= num_demos;
      double var = 0.0;
      for (int m = 0; m < num_demos; ++m) {
        const double e = a.in_demo(m)->time - b.in_demo(m)->time - mean;
        var += e * e;
      }
      var /= (num_demos - 1);
      // Two flow starts coincide by construction: never a synchronisation point.
      const bool both_starts = a.id.is_start() && b.id.is_start();
      const bool sync = !both_starts && std::abs(mean) < config.mean_threshold && var < config.var_threshold;
      out.pairs.push_back({a.id, b.id, mean, var, sync});
      if (sync) {
        sp_index.emplace_back(i, j);
        components.join(i, j);
      }
    }
  }
  // pairs: order by a's flow, then a's time (the outer loop already does), then b's flow.
  std::stable_sort(out.pairs.begin(), out.pairs.end(), [](const TransitionPair& x, const TransitionPair& y) {
    return x.a.flow < y.a.flow;
  });

  // Chain SPs into groups; a group with two transitions of one flow cannot switch jointly.
  std::vector<bool> rejected_root(T, false);
  std::vector<int> conflict_flow(T, -1);
  std::vector<std::vector<TransitionId>> group_of_root(T);
  for (int i = 0; i < T; ++i) {
    bool in_sp = false;
    for (const auto& [x, y] : sp_index) in_sp = in_sp || x == i || y == i;
    if (in_sp) group_of_root[components.root(i)].push_back(complete[i]->id);
  }
  for (int r = 0; r < T; ++r) {
    auto& g = group_of_root[r];
    if (g.empty()) continue;
    std::sort(g.begin(), g.end());
    for (size_t k = 1; k < g.size(); ++k) {
      if (g[k].flow == g[k - 1].flow && !rejected_root[r]) {
        rejected_root[r] = true;
        conflict_flow[r] = g[k].flow;
      }
    }
  }
  for (int r = 0; r < T; ++r) {
    if (group_of_root[r].empty()) continue;
    if (rejected_root[r]) {
      for (const auto& id : group_of_root[r]) {
        out.skipped.push_back({id, num_demos,
                               "its synchronisation points chain into a group with two transitions of flow " +
                                   graphs[conflict_flow[r]].flow_name + ", which cannot switch as one"});
      }
    } else {
      out.groups.push_back(group_of_root[r]);
    }
  }
  for (auto& p : out.pairs) {
    if (!p.sync) continue;
    const int ra = components.root(static_cast<int>(
        std::find_if(complete.begin(), complete.end(), [&](const Transition* t) { return t->id == p.a; }) -
        complete.begin()));
    if (rejected_root[ra]) p.sync = false;
    else out.sync_points.emplace_back(p.a, p.b);
  }
  return out;
}

}  // namespace seqsync
