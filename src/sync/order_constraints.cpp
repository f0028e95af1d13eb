// Order constraints (thesis 6.4): transitions of different flows that the demonstrations always
// show in one order, well apart, without being synchronised (a handover: the receiver closes its
// grasp before the giver opens). What the flows' own order and the sync groups imply is left out.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "seqsync/sync/sync_points.hpp"

namespace seqsync {

namespace {

// A non-repeating transition that is not a flow start, with its time in each demonstration.
struct Event {
  TransitionId id;
  std::vector<double> time;  // per demonstration, NaN where it does not occur
  double mean_time = 0.0;
  int node = 0;  // in the contracted graph: its sync group, or itself
};

// How u and v are ordered over the demonstrations that have both.
struct Order {
  int both = 0;  // demonstrations with both
  double min_lag = std::numeric_limits<double>::infinity();
  bool always_before = true;  // v starts at least `lag` after u wherever both occur
};

Order order_of(const Event& u, const Event& v, double lag) {
  Order o;
  for (size_t m = 0; m < u.time.size(); ++m) {
    if (std::isnan(u.time[m]) || std::isnan(v.time[m])) continue;
    ++o.both;
    const double d = v.time[m] - u.time[m];
    o.min_lag = std::min(o.min_lag, d);
    if (!(d >= lag - 1e-9)) o.always_before = false;
  }
  o.always_before = o.always_before && o.both > 0;
  return o;
}

}  // namespace

std::vector<OrderConstraint> find_order_constraints(const std::vector<SequenceGraph>& graphs, int num_demos,
                                                    const SyncAnalysis& analysis) {
  const SyncConfig& config = analysis.config;
  std::vector<Event> events;
  const int groups = static_cast<int>(analysis.groups.size());
  for (const SequenceGraph& g : graphs)
    for (const Transition& t : g.transitions) {
      if (t.id.is_start() || t.repeats()) continue;
      Event e;
      e.id = t.id;
      e.time.assign(static_cast<size_t>(num_demos), std::nan(""));
      for (const TransitionOccurrence& o : t.occurrences)
        if (o.demo >= 0 && o.demo < num_demos) e.time[static_cast<size_t>(o.demo)] = o.time;
      e.mean_time = t.mean_time();
      const int group = analysis.group_of(t.id);
      e.node = group >= 0 ? group : -1;
      events.push_back(std::move(e));
    }
  // Contracted nodes: the sync groups (0..groups-1), then each event outside a group.
  int nodes = groups;
  for (Event& e : events)
    if (e.node < 0) e.node = nodes++;

  // Edges of the contracted graph: every consistent order, within a flow (structure: any strict
  // order) or across flows (a candidate: at least the minimum lag, with enough support).
  const int min_demos = std::max(2, static_cast<int>(std::ceil(config.min_support * num_demos - 1e-9)));
  std::vector<std::vector<char>> edge(static_cast<size_t>(nodes), std::vector<char>(static_cast<size_t>(nodes), 0));
  std::vector<std::vector<char>> structural = edge;
  struct Candidate {
    int u, v;
    Order order;
  };
  std::vector<Candidate> candidates;
  for (size_t i = 0; i < events.size(); ++i)
    for (size_t j = 0; j < events.size(); ++j) {
      const Event &u = events[i], &v = events[j];
      if (i == j || u.node == v.node) continue;
      const bool same_flow = u.id.flow == v.id.flow;
      const Order o = order_of(u, v, same_flow ? 1e-6 : config.order_min_lag);
      if (!o.always_before) continue;
      if (same_flow) {
        edge[u.node][v.node] = structural[u.node][v.node] = 1;
      } else if (o.both >= min_demos) {
        edge[u.node][v.node] = 1;
        candidates.push_back({static_cast<int>(i), static_cast<int>(j), o});
      }
    }
  // Reachability by a path of at least two edges: from each node, what its successors reach.
  std::vector<std::vector<char>> reach(static_cast<size_t>(nodes), std::vector<char>(static_cast<size_t>(nodes), 0));
  for (int s = 0; s < nodes; ++s) {
    std::vector<int> stack;
    for (int w = 0; w < nodes; ++w)
      if (edge[s][w]) stack.push_back(w);
    std::vector<char> seen(static_cast<size_t>(nodes), 0);
    for (int w : stack) seen[w] = 1;
    // Nodes reachable from a successor of s through one more edge or more.
    std::vector<int> frontier = stack;
    while (!frontier.empty()) {
      const int w = frontier.back();
      frontier.pop_back();
      for (int x = 0; x < nodes; ++x)
        if (edge[w][x] && !reach[s][x]) {
          reach[s][x] = 1;
          if (!seen[x]) {
            seen[x] = 1;
            frontier.push_back(x);
          }
        }
    }
  }

  std::vector<OrderConstraint> out;
  for (const Candidate& c : candidates) {
    const Event &u = events[c.u], &v = events[c.v];
    if (structural[u.node][v.node] || reach[u.node][v.node]) continue;  // implied
    OrderConstraint oc;
    oc.before = u.id;
    oc.after = v.id;
    oc.min_lag = c.order.min_lag;
    oc.demonstrations = c.order.both;
    oc.support = num_demos > 0 ? static_cast<double>(c.order.both) / num_demos : 0.0;
    out.push_back(oc);
  }
  std::map<TransitionId, double> mean_time;
  for (const Event& e : events) mean_time[e.id] = e.mean_time;
  std::sort(out.begin(), out.end(), [&](const OrderConstraint& x, const OrderConstraint& y) {
    return std::make_tuple(x.before.flow, mean_time[x.before], mean_time[x.after], x.after) <
           std::make_tuple(y.before.flow, mean_time[y.before], mean_time[y.after], y.after);
  });
  return out;
}

}  // namespace seqsync
