// Algorithm 2 of the thesis, implementing its intent: |mean| against the mean threshold, the
// sample variance against the variance threshold, transition b read from the other flow's graph.
// Generalised to loops (occurrences matched nearest first), partial support, alternative
// predecessors (pooled entries) and scale-free thresholds; docs/synchronisation.md.
#include "seqsync/sync/sync_points.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>
#include <tuple>

#include "seqsync/data/error.hpp"

namespace seqsync {

const char* to_string(ThresholdMethod m) { return m == ThresholdMethod::auto_ ? "auto" : "fixed"; }

bool parse_threshold_method(const std::string& s, ThresholdMethod& out) {
  if (s == "fixed")
    out = ThresholdMethod::fixed;
  else if (s == "auto")
    out = ThresholdMethod::auto_;
  else
    return false;
  return true;
}

std::string check(const SyncConfig& config) {
  if (!(config.mean_threshold > 0.0) || !std::isfinite(config.mean_threshold))
    return "mean threshold must be a positive number of seconds";
  if (!(config.var_threshold > 0.0) || !std::isfinite(config.var_threshold))
    return "variance threshold must be a positive number of s^2";
  if (!(config.min_support > 0.0 && config.min_support <= 1.0)) return "minimum support must be a fraction in (0, 1]";
  if (!(config.order_min_lag > 0.0) || !std::isfinite(config.order_min_lag))
    return "the order constraints' minimum lag must be a positive number of seconds";
  return "";
}

AutoThresholds auto_thresholds(double tempo) { return {tempo / 8.0, (tempo / 4.0) * (tempo / 4.0)}; }

double set_tempo(const std::vector<SequenceGraph>& graphs) {
  std::vector<double> durations;
  for (const auto& g : graphs) {
    std::map<int, std::vector<double>> times;  // demo -> switch times, the start included
    for (const auto& t : g.transitions)
      for (const auto& o : t.occurrences) times[o.demo].push_back(o.time);
    for (auto& [demo, ts] : times) {
      std::sort(ts.begin(), ts.end());
      for (size_t k = 1; k < ts.size(); ++k) durations.push_back(ts[k] - ts[k - 1]);
    }
  }
  if (durations.empty()) return 0.0;
  const size_t n = durations.size();
  std::nth_element(durations.begin(), durations.begin() + static_cast<std::ptrdiff_t>(n / 2), durations.end());
  const double upper = durations[n / 2];
  if (n % 2 == 1) return upper;
  const double lower = *std::max_element(durations.begin(), durations.begin() + static_cast<std::ptrdiff_t>(n / 2));
  return 0.5 * (lower + upper);
}

std::vector<std::pair<int, int>> match_nearest(const std::vector<double>& a, const std::vector<double>& b) {
  // The nearest remaining pair of different sides is always adjacent in time order (anything
  // between them would be nearer to one of them), so greedy matching needs only adjacent
  // candidates: a merge, a linked list and a heap, O((n + m) log(n + m)).
  const int n = static_cast<int>(a.size()), m = static_cast<int>(b.size());
  std::vector<std::pair<int, int>> out;
  if (n == 0 || m == 0) return out;
  struct Item {
    double t;
    bool is_b;
    int index;
  };
  std::vector<Item> items;
  items.reserve(static_cast<size_t>(n + m));
  int i = 0, j = 0;
  while (i < n || j < m) {
    if (j >= m || (i < n && a[i] <= b[j]))
      items.push_back({a[i], false, i}), ++i;
    else
      items.push_back({b[j], true, j}), ++j;
  }
  const int total = n + m;
  std::vector<int> prev(total), next(total);
  std::vector<bool> alive(total, true);
  for (int k = 0; k < total; ++k) prev[k] = k - 1, next[k] = k + 1 < total ? k + 1 : -1;
  // (distance, a index, b index, left item, right item); smallest first.
  using Candidate = std::tuple<double, int, int, int, int>;
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> heap;
  auto consider = [&](int l, int r) {
    if (l < 0 || r < 0 || items[l].is_b == items[r].is_b) return;
    const int ia = items[l].is_b ? items[r].index : items[l].index;
    const int ib = items[l].is_b ? items[l].index : items[r].index;
    heap.emplace(items[r].t - items[l].t, ia, ib, l, r);
  };
  for (int k = 0; k + 1 < total; ++k) consider(k, k + 1);
  while (!heap.empty()) {
    const auto [d, ia, ib, l, r] = heap.top();
    heap.pop();
    if (!alive[l] || !alive[r]) continue;
    out.emplace_back(ia, ib);
    alive[l] = alive[r] = false;
    const int before = prev[l], after = next[r];
    if (before >= 0) next[before] = after;
    if (after >= 0) prev[after] = before;
    consider(before, after);
  }
  std::sort(out.begin(), out.end());
  return out;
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
  int entries = 0;
  for (const auto& t : g.transitions) entries += !t.id.is_start() && t.id.to == id.to ? 1 : 0;
  if (id.is_start() || entries < 2) return g.mp_names[id.to];
  return g.mp_names[id.from] + ">" + g.mp_names[id.to];
}

int SyncAnalysis::group_of(const TransitionId& t) const {
  for (size_t g = 0; g < groups.size(); ++g)
    if (std::find(groups[g].begin(), groups[g].end(), t) != groups[g].end()) return static_cast<int>(g);
  return -1;
}

const JointSwitch* SyncAnalysis::joint_switch(int g, const TransitionId& t, int demo, int sample) const {
  if (g < 0 || g >= static_cast<int>(joint_switches.size())) return nullptr;
  const auto& js = joint_switches[static_cast<size_t>(g)];
  auto it = std::lower_bound(js.begin(), js.end(), demo, [](const JointSwitch& s, int d) { return s.demo < d; });
  for (; it != js.end() && it->demo == demo; ++it)
    for (const auto& [id, s] : it->members)
      if (id == t && s == sample) return &*it;
  return nullptr;
}

const TransitionPair* SyncAnalysis::find(const TransitionId& a, const TransitionId& b) const {
  for (const auto& p : pairs)
    if (p.a == a && p.b == b) return &p;
  return nullptr;
}

namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int root(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(int a, int b) {
    a = root(a), b = root(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// The switches into one MP of one flow: one edge, or every edge entering it from another MP
// (alternative predecessors). A flow's start is an entry of its own.
struct Entry {
  int flow = 0;
  std::vector<int> edges;  // indices into the flow's transitions
  int demonstrations = 0;  // demonstrations with at least one switch
  bool eligible = false;   // enough support to take part
  // Per demonstration: the switches in time order, each (time, sample, edge).
  struct Switch {
    double time;
    int sample;
    int edge;
  };
  std::vector<std::vector<Switch>> by_demo;
};

void accumulate(PairStatistics& s, const std::vector<double>& diffs, int demonstrations, int num_demos) {
  s.matched = static_cast<int>(diffs.size());
  s.demonstrations = demonstrations;
  s.support = static_cast<double>(demonstrations) / num_demos;
  if (diffs.empty()) return;
  double mean = 0.0;
  for (double d : diffs) mean += d;
  mean /= static_cast<double>(diffs.size());
  double var = 0.0;
  for (double d : diffs) var += (d - mean) * (d - mean);
  s.mean = mean;
  s.variance = diffs.size() > 1 ? var / static_cast<double>(diffs.size() - 1) : 0.0;
}

}  // namespace

SyncAnalysis find_sync_points(const std::vector<SequenceGraph>& graphs, int num_demos, const SyncConfig& given,
                              const std::string& where) {
  // The message keeps the input's name in front, as before (the CLI's text is unchanged).
  if (const std::string problem = check(given); !problem.empty())
    throw ConfigError(where.empty() ? problem : where + ": " + problem);
  if (num_demos < 2) {
    throw InputError(where, 0,
                     "synchronisation points need at least two demonstrations, found " + std::to_string(num_demos));
  }
  // The limits come first, on counts alone: nothing product-sized is allocated before them.
  {
    long long transitions = 0;
    for (const auto& g : graphs) transitions += static_cast<long long>(g.transitions.size());
    if (transitions > kMaxSyncTransitions) {
      throw InputError(where, 0,
                       std::to_string(transitions) +
                           " different transitions in the flows' sequence graphs, more than "
                           "the limit of " +
                           std::to_string(kMaxSyncTransitions) +
                           " for synchronisation points (docs/formats.md, \"Limits\"); are the labels right? A "
                           "label that changes every sample makes every sample an MP");
    }
  }
  SyncAnalysis out;
  out.demonstrations = num_demos;
  out.config = given;
  out.tempo = set_tempo(graphs);
  if (given.method == ThresholdMethod::auto_) {
    if (!(out.tempo > 0.0))
      throw InputError(where, 0, "automatic thresholds need at least one MP that ends in a transition");
    const AutoThresholds th = auto_thresholds(out.tempo);
    out.config.mean_threshold = th.mean;
    out.config.var_threshold = th.variance;
  }
  const SyncConfig& config = out.config;
  // A support of at least min_support, and of two demonstrations (a variance needs two).
  const auto supported = [&](int demos) {
    return demos >= 2 && static_cast<double>(demos) >= config.min_support * num_demos - 1e-9;
  };

  // Entries per flow, and the entry of every edge.
  const int F = static_cast<int>(graphs.size());
  std::vector<Entry> entries;
  std::vector<std::vector<int>> entry_of(static_cast<size_t>(F));
  for (int c = 0; c < F; ++c) {
    const SequenceGraph& g = graphs[c];
    entry_of[c].assign(g.transitions.size(), -1);
    std::map<std::pair<bool, int>, int> index;  // (is start, MP entered) -> entry
    for (size_t k = 0; k < g.transitions.size(); ++k) {
      const TransitionId& id = g.transitions[k].id;
      auto [it, added] = index.emplace(std::make_pair(id.is_start(), id.to), static_cast<int>(entries.size()));
      if (added) {
        entries.emplace_back();
        entries.back().flow = c;
        entries.back().by_demo.resize(static_cast<size_t>(num_demos));
      }
      entries[it->second].edges.push_back(static_cast<int>(k));
      entry_of[c][k] = it->second;
    }
  }
  for (Entry& e : entries) {
    const SequenceGraph& g = graphs[e.flow];
    for (int k : e.edges)
      for (const auto& o : g.transitions[k].occurrences) e.by_demo[o.demo].push_back({o.time, o.sample, k});
    for (auto& sw : e.by_demo) {
      std::sort(sw.begin(), sw.end(), [](const Entry::Switch& x, const Entry::Switch& y) { return x.time < y.time; });
      e.demonstrations += sw.empty() ? 0 : 1;
    }
    e.eligible = supported(e.demonstrations);
    if (e.eligible) continue;
    for (int k : e.edges) {
      const Transition& t = g.transitions[k];
      out.skipped.push_back(
          {t.id, t.demonstrations,
           "occurs in " + std::to_string(e.demonstrations) + " of " + std::to_string(num_demos) + " demonstrations"});
    }
  }

  // Matching pairs entries' switches demonstration by demonstration, min(count a, count b) of them:
  // counted before any is stored.
  {
    long long matched = 0;
    for (size_t ea = 0; ea < entries.size(); ++ea)
      for (size_t eb = ea + 1; eb < entries.size(); ++eb) {
        if (!entries[ea].eligible || !entries[eb].eligible || entries[ea].flow == entries[eb].flow) continue;
        for (int m = 0; m < num_demos; ++m)
          matched += static_cast<long long>(std::min(entries[ea].by_demo[m].size(), entries[eb].by_demo[m].size()));
      }
    if (matched > kMaxMatchedSwitches) {
      throw InputError(where, 0,
                       std::to_string(matched) + " matched pairs of switches to compare, more than the limit of " +
                           std::to_string(kMaxMatchedSwitches) +
                           " for synchronisation points (docs/formats.md, \"Limits\"); are the labels right?");
    }
  }

  // Match every pair of eligible entries of different flows, demonstration by demonstration;
  // each matched pair of switches is also attributed to its pair of edges.
  struct EntryPair {
    PairStatistics stats;                                                // stats.sync: the entries pass
    std::map<std::pair<int, int>, std::vector<MatchedSwitch>> by_edges;  // (edge a, edge b)
  };
  std::map<std::pair<int, int>, EntryPair> entry_pairs;
  const auto compare = [&](int ea, int eb) -> EntryPair& {
    auto [it, added] = entry_pairs.try_emplace({ea, eb});
    EntryPair& ep = it->second;
    if (!added) return ep;
    const Entry& A = entries[ea];
    const Entry& B = entries[eb];
    std::vector<double> diffs, ta, tb;
    int demos = 0;
    for (int m = 0; m < num_demos; ++m) {
      const auto& sa = A.by_demo[m];
      const auto& sb = B.by_demo[m];
      if (sa.empty() || sb.empty()) continue;
      ta.clear(), tb.clear();
      for (const auto& s : sa) ta.push_back(s.time);
      for (const auto& s : sb) tb.push_back(s.time);
      const auto matched = match_nearest(ta, tb);
      demos += matched.empty() ? 0 : 1;
      for (const auto& [i, j] : matched) {
        diffs.push_back(sa[i].time - sb[j].time);
        ep.by_edges[{sa[i].edge, sb[j].edge}].push_back({m, sa[i].time, sb[j].time, sa[i].sample, sb[j].sample});
      }
    }
    accumulate(ep.stats, diffs, demos, num_demos);
    // Two flow starts coincide by construction: never a synchronisation point.
    const bool both_starts =
        graphs[A.flow].transitions[A.edges[0]].id.is_start() && graphs[B.flow].transitions[B.edges[0]].id.is_start();
    ep.stats.sync = !both_starts && supported(ep.stats.demonstrations) &&
                    std::abs(ep.stats.mean) < config.mean_threshold && ep.stats.variance < config.var_threshold;
    return ep;
  };

  // Pairs in the documented order: a's flow, a's time, b's flow, b's time.
  std::vector<int> offset(static_cast<size_t>(F) + 1, 0);  // global edge index = offset[flow] + k
  for (int c = 0; c < F; ++c) offset[c + 1] = offset[c] + static_cast<int>(graphs[c].transitions.size());
  UnionFind components(offset[F]);
  std::vector<bool> in_sp(static_cast<size_t>(offset[F]), false);
  for (int fa = 0; fa < F; ++fa) {
    for (size_t ka = 0; ka < graphs[fa].transitions.size(); ++ka) {
      const int ea = entry_of[fa][ka];
      if (!entries[ea].eligible) continue;
      for (int fb = fa + 1; fb < F; ++fb) {
        for (size_t kb = 0; kb < graphs[fb].transitions.size(); ++kb) {
          const int eb = entry_of[fb][kb];
          if (!entries[eb].eligible) continue;
          EntryPair& ep = compare(ea, eb);
          const auto it = ep.by_edges.find({static_cast<int>(ka), static_cast<int>(kb)});
          if (it == ep.by_edges.end()) continue;
          TransitionPair p;
          p.a = graphs[fa].transitions[ka].id;
          p.b = graphs[fb].transitions[kb].id;
          p.occurrences = std::move(it->second);  // each edge pair is read once
          std::vector<double> diffs;
          int demos = 0;
          for (size_t k = 0; k < p.occurrences.size(); ++k) {
            diffs.push_back(p.occurrences[k].a - p.occurrences[k].b);
            demos += k == 0 || p.occurrences[k].demo != p.occurrences[k - 1].demo ? 1 : 0;
          }
          PairStatistics own;
          accumulate(own, diffs, demos, num_demos);
          p.mean = own.mean;
          p.variance = own.variance;
          p.support = own.support;
          p.pooled = entries[ea].edges.size() > 1 || entries[eb].edges.size() > 1;
          p.entry = ep.stats;
          if (!p.entry.sync && own.demonstrations < 2) continue;  // nothing to compare on its own
          if (p.entry.sync) {
            const int ga = offset[fa] + static_cast<int>(ka), gb = offset[fb] + static_cast<int>(kb);
            components.join(ga, gb);
            in_sp[ga] = in_sp[gb] = true;
          }
          out.pairs.push_back(std::move(p));
        }
      }
    }
  }

  // Chain SPs into groups. Two members of one flow can switch as one only as alternatives: two
  // edges into the same MP from different MPs, of which a demonstration takes one at a time.
  const auto id_of = [&](int global) {
    int c = 0;
    while (offset[c + 1] <= global) ++c;
    return graphs[c].transitions[global - offset[c]].id;
  };
  std::map<int, std::vector<TransitionId>> by_root;
  for (int i = 0; i < offset[F]; ++i)
    if (in_sp[i]) by_root[components.root(i)].push_back(id_of(i));
  std::map<int, bool> rejected;
  std::vector<int> root_of_group;
  for (auto& [root, members] : by_root) {
    std::sort(members.begin(), members.end());
    int conflict = -1;
    for (size_t k = 1; k < members.size() && conflict < 0; ++k) {
      const TransitionId& x = members[k - 1];
      const TransitionId& y = members[k];
      if (x.flow == y.flow && (x.to != y.to || x.is_start() || y.is_start())) conflict = x.flow;
    }
    rejected[root] = conflict >= 0;
    if (conflict < 0) {
      out.groups.push_back(members);
      root_of_group.push_back(root);
      continue;
    }
    for (const auto& id : members) {
      out.skipped.push_back({id, graphs[id.flow].find(id)->demonstrations,
                             "its synchronisation points chain into a group with two transitions of flow " +
                                 graphs[conflict].flow_name + ", which cannot switch as one"});
    }
  }
  const auto global_of = [&](const TransitionId& id) {
    const auto& ts = graphs[id.flow].transitions;
    return offset[id.flow] +
           static_cast<int>(std::find_if(ts.begin(), ts.end(), [&](const Transition& t) { return t.id == id; }) -
                            ts.begin());
  };
  // One SP per pair of entries and group: its edge pair whose MPs before the switch occur in the
  // most demonstrations (the main path, not an optional MP), then the most supported one. The other
  // edge pairs of the entries in that group are alternatives: members, not listed as SPs. (Edge
  // pairs of two entries that never share a switch, such as a loop's first entry and its
  // repetitions, are in different groups: each is an SP.)
  const auto mp_demos = [&](const TransitionId& id) {
    if (id.is_start()) return num_demos;
    std::vector<int> demos;
    for (const SampleRange& s : graphs[id.flow].nodes[id.from].segments) demos.push_back(s.demo);
    std::sort(demos.begin(), demos.end());
    return static_cast<int>(std::unique(demos.begin(), demos.end()) - demos.begin());
  };
  std::map<std::tuple<int, int, int>, size_t> representative;  // (entry a, entry b, group root) -> pair
  for (size_t k = 0; k < out.pairs.size(); ++k) {
    TransitionPair& p = out.pairs[k];
    if (!p.entry.sync) continue;
    if (rejected[components.root(global_of(p.a))]) {
      p.entry.sync = false;
      continue;
    }
    const auto key = std::make_tuple(entry_of[p.a.flow][static_cast<size_t>(global_of(p.a) - offset[p.a.flow])],
                                     entry_of[p.b.flow][static_cast<size_t>(global_of(p.b) - offset[p.b.flow])],
                                     components.root(global_of(p.a)));
    const auto rank = [&](const TransitionPair& q) {
      return std::make_tuple(std::min(mp_demos(q.a), mp_demos(q.b)), mp_demos(q.a) + mp_demos(q.b), q.support);
    };
    auto [it, added] = representative.emplace(key, k);
    if (!added && rank(p) > rank(out.pairs[it->second])) it->second = k;
  }
  std::vector<size_t> listed;
  for (const auto& [key, k] : representative) listed.push_back(k);
  std::sort(listed.begin(), listed.end());
  for (size_t k : listed) {
    out.pairs[k].sync = true;
    out.sync_points.emplace_back(out.pairs[k].a, out.pairs[k].b);
  }

  // The joint switches of every group: its members' occurrences linked by matched pairs.
  out.joint_switches.resize(out.groups.size());
  for (size_t g = 0; g < out.groups.size(); ++g) {
    std::map<std::tuple<int, int, int>, int> node;  // (demo, global edge, sample) -> index
    std::vector<std::tuple<int, int, int>> keys;
    const auto index_of = [&](int demo, int edge, int sample) {
      auto [it, added] = node.emplace(std::make_tuple(demo, edge, sample), static_cast<int>(keys.size()));
      if (added) keys.emplace_back(demo, edge, sample);
      return it->second;
    };
    std::vector<std::pair<int, int>> links;
    for (const auto& p : out.pairs) {
      if (!p.entry.sync || components.root(global_of(p.a)) != root_of_group[g]) continue;
      const int ga = global_of(p.a), gb = global_of(p.b);
      for (const auto& o : p.occurrences)
        links.emplace_back(index_of(o.demo, ga, o.a_sample), index_of(o.demo, gb, o.b_sample));
    }
    UnionFind linked(static_cast<int>(keys.size()));
    for (const auto& [x, y] : links) linked.join(x, y);
    std::map<int, JointSwitch> by_component;
    for (int k = 0; k < static_cast<int>(keys.size()); ++k) {
      const auto& [demo, edge, sample] = keys[k];
      JointSwitch& js = by_component[linked.root(k)];
      js.demo = demo;
      js.members.emplace_back(id_of(edge), sample);
    }
    auto& list = out.joint_switches[g];
    for (auto& [root, js] : by_component) list.push_back(std::move(js));
    std::sort(list.begin(), list.end(), [](const JointSwitch& x, const JointSwitch& y) {
      const int sx = std::min_element(x.members.begin(), x.members.end(), [](auto& l, auto& r) {
                       return l.second < r.second;
                     })->second;
      const int sy = std::min_element(y.members.begin(), y.members.end(), [](auto& l, auto& r) {
                       return l.second < r.second;
                     })->second;
      return std::tie(x.demo, sx) < std::tie(y.demo, sy);
    });
  }
  out.order_constraints = find_order_constraints(graphs, num_demos, out);
  return out;
}

}  // namespace seqsync
