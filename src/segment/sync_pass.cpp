// Coincident switches of different flows, the consistency measure on them, and the Segmenter's
// synchronisation-aware second pass: unify the MP names of one moment across demonstrations, then
// snap its two boundaries to one sample.
#include "seqsync/segment/sync_pass.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "seqsync/data/speed.hpp"
#include "seqsync/segment/segmenter.hpp"
#include "seqsync/sync/sync_points.hpp"

namespace seqsync {

std::vector<LabelChange> label_changes(const std::vector<int>& labels) {
  std::vector<LabelChange> out;
  for (size_t i = 1; i < labels.size(); ++i)
    if (labels[i] != labels[i - 1]) out.push_back({static_cast<int>(i), labels[i - 1], labels[i]});
  return out;
}

std::vector<CoincidentSwitch> coincident_switches(const DemoSet& set,
                                                  const std::vector<std::vector<std::vector<int>>>& labels,
                                                  double window_s) {
  std::vector<CoincidentSwitch> out;
  const int flows = static_cast<int>(labels.size());
  for (size_t m = 0; m < set.demos.size(); ++m) {
    const Eigen::VectorXd& t = set.demos[m].t;
    std::vector<std::vector<LabelChange>> changes(static_cast<size_t>(flows));
    for (int c = 0; c < flows; ++c) changes[static_cast<size_t>(c)] = label_changes(labels[static_cast<size_t>(c)][m]);
    for (int a = 0; a < flows; ++a) {
      for (int b = a + 1; b < flows; ++b) {
        const auto& ca = changes[static_cast<size_t>(a)];
        const auto& cb = changes[static_cast<size_t>(b)];
        // One to one, nearest pairs first (the synchronisation analysis's matching); the pairs
        // within the window are exactly those greedy matching restricted to the window picks, since
        // nearer pairs are always taken first.
        std::vector<double> ta, tb;
        for (const LabelChange& x : ca) ta.push_back(t[x.sample]);
        for (const LabelChange& x : cb) tb.push_back(t[x.sample]);
        std::vector<CoincidentSwitch> found;
        for (const auto& [i, j] : match_nearest(ta, tb)) {
          if (std::abs(ta[static_cast<size_t>(i)] - tb[static_cast<size_t>(j)]) > window_s + 1e-9) continue;
          found.push_back({static_cast<int>(m), a, b, ca[static_cast<size_t>(i)], cb[static_cast<size_t>(j)]});
        }
        std::sort(found.begin(), found.end(),
                  [](const CoincidentSwitch& x, const CoincidentSwitch& y) { return x.a.sample < y.a.sample; });
        out.insert(out.end(), found.begin(), found.end());
      }
    }
  }
  return out;
}

namespace {

// Labels of a labelled set as [flow][demo][sample].
std::vector<std::vector<std::vector<int>>> labels_of(const DemoSet& set) {
  std::vector<std::vector<std::vector<int>>> out(set.task.flows.size());
  for (size_t c = 0; c < out.size(); ++c)
    for (const auto& d : set.demos) out[c].push_back(d.labels.at(c));
  return out;
}

// The names of a coincident switch: (flow_a, flow_b, from_a, to_a, from_b, to_b).
using SwitchKey = std::tuple<int, int, int, int, int, int>;
SwitchKey key_of(const CoincidentSwitch& s) { return {s.flow_a, s.flow_b, s.a.from, s.a.to, s.b.from, s.b.to}; }

}  // namespace

Consistency measure_consistency(const DemoSet& set, double window_s) {
  Consistency out;
  out.window_s = window_s;
  const auto labels = labels_of(set);
  for (size_t c = 0; c < set.task.flows.size(); ++c) {
    FlowConsistency f;
    f.flow = set.task.flows[c].name;
    std::set<std::vector<std::string>> distinct;
    for (const auto& l : labels[c]) {
      std::vector<std::string> sequence;
      if (!l.empty()) sequence.push_back(set.mp_names[c][static_cast<size_t>(l.front())]);
      for (const LabelChange& change : label_changes(l))
        sequence.push_back(set.mp_names[c][static_cast<size_t>(change.to)]);
      distinct.insert(sequence);
      f.sequences.push_back(std::move(sequence));
    }
    f.distinct_sequences = static_cast<int>(distinct.size());
    out.flows.push_back(std::move(f));
  }
  std::map<SwitchKey, CoincidentPair> pairs;
  for (const CoincidentSwitch& s : coincident_switches(set, labels, window_s)) {
    CoincidentPair& p = pairs[key_of(s)];
    if (p.demos.empty()) {
      auto name = [&](int flow, int mp) { return set.mp_names[static_cast<size_t>(flow)][static_cast<size_t>(mp)]; };
      p.flow_a = set.task.flows[static_cast<size_t>(s.flow_a)].name;
      p.flow_b = set.task.flows[static_cast<size_t>(s.flow_b)].name;
      p.from_a = name(s.flow_a, s.a.from);
      p.to_a = name(s.flow_a, s.a.to);
      p.from_b = name(s.flow_b, s.b.from);
      p.to_b = name(s.flow_b, s.b.to);
    }
    if (p.demos.empty() || p.demos.back() != s.demo) p.demos.push_back(s.demo);
    const Eigen::VectorXd& t = set.demos[static_cast<size_t>(s.demo)].t;
    p.max_offset = std::max(p.max_offset, std::abs(t[s.a.sample] - t[s.b.sample]));
  }
  for (auto& entry : pairs) out.pairs.push_back(std::move(entry.second));
  std::stable_sort(out.pairs.begin(), out.pairs.end(),
                   [](const CoincidentPair& x, const CoincidentPair& y) { return x.demos.size() > y.demos.size(); });
  out.best_pair_demos = out.pairs.empty() ? 0 : static_cast<int>(out.pairs.front().demos.size());
  return out;
}

std::string consistency_to_json(const Consistency& consistency, const DemoSet& set) {
  nlohmann::json flows = nlohmann::json::object();
  for (const FlowConsistency& f : consistency.flows)
    flows[f.flow] = {{"sequences", f.sequences}, {"distinct_sequences", f.distinct_sequences}};
  nlohmann::json pairs = nlohmann::json::array();
  for (const CoincidentPair& p : consistency.pairs) {
    nlohmann::json demos = nlohmann::json::array();
    for (int m : p.demos) demos.push_back(set.demos[static_cast<size_t>(m)].name);
    pairs.push_back({{"a", {{"flow", p.flow_a}, {"from", p.from_a}, {"to", p.to_a}}},
                     {"b", {{"flow", p.flow_b}, {"from", p.from_b}, {"to", p.to_b}}},
                     {"demos", demos},
                     {"max_offset", p.max_offset}});
  }
  return nlohmann::json{{"window", consistency.window_s},
                        {"flows", flows},
                        {"coincident_pairs", pairs},
                        {"best_pair_demos", consistency.best_pair_demos}}
      .dump();
}

std::string check(const SyncPassConfig& c) {
  if (!(c.window_s >= 0.0 && c.window_s <= 10.0)) return "sync-pass window must be in [0, 10] s";
  if (!(c.snap_window_s >= 0.0 && c.snap_window_s <= c.window_s))
    return "sync-pass snap window must be in [0, window] s";
  if (!(c.goal_tolerance >= 0.0 && c.goal_tolerance <= 10.0)) return "sync-pass goal tolerance must be in [0, 10]";
  if (!(c.min_support >= 0.0 && c.min_support <= 1.0)) return "sync-pass minimum support must be in [0, 1]";
  return "";
}

namespace {

// The samples [begin, end) of one run of a flow's labels around a label change: the run the
// change ends (before) and the run it starts (after).
struct Runs {
  int before_begin = 0, change = 0, after_end = 0;
};
Runs runs_around(const std::vector<int>& labels, int change) {
  Runs r;
  r.change = change;
  r.before_begin = change - 1;
  while (r.before_begin > 0 &&
         labels[static_cast<size_t>(r.before_begin - 1)] == labels[static_cast<size_t>(change - 1)])
    --r.before_begin;
  r.after_end = change + 1;
  while (r.after_end < static_cast<int>(labels.size()) &&
         labels[static_cast<size_t>(r.after_end)] == labels[static_cast<size_t>(change)])
    ++r.after_end;
  return r;
}

// The data the pass needs beyond the labels: per flow, each demonstration's controls, and the RMS
// spread of the end points of all runs (the scale "similar end points" is measured in).
struct PassData {
  std::vector<std::vector<Eigen::MatrixXd>> controls;  // [flow][demo]: dims x n
  std::vector<double> scale;                           // [flow]
};

Eigen::VectorXd end_point(const DemoSet& set, const PassData& data, int flow, int demo, int begin, int end) {
  const Eigen::MatrixXd& X = data.controls[static_cast<size_t>(flow)][static_cast<size_t>(demo)];
  return settled_position(set.demos[static_cast<size_t>(demo)].t.segment(begin, end - begin),
                          X.middleCols(begin, end - begin));
}

PassData pass_data(const DemoSet& set, const Segmentation& seg) {
  PassData data;
  for (size_t c = 0; c < seg.flows.size(); ++c) {
    std::vector<Eigen::MatrixXd> controls;
    for (const auto& d : set.demos) controls.push_back(feature_rows(d.F, set.task.flows[c].controls));
    data.controls.push_back(std::move(controls));
  }
  for (size_t c = 0; c < seg.flows.size(); ++c) {
    std::vector<Eigen::VectorXd> ends;
    for (size_t m = 0; m < set.demos.size(); ++m) {
      const auto& l = seg.flows[c].labels[m];
      int begin = 0;
      for (const LabelChange& change : label_changes(l)) {
        ends.push_back(end_point(set, data, static_cast<int>(c), static_cast<int>(m), begin, change.sample));
        begin = change.sample;
      }
      if (!l.empty())
        ends.push_back(
            end_point(set, data, static_cast<int>(c), static_cast<int>(m), begin, static_cast<int>(l.size())));
    }
    Eigen::MatrixXd X(ends.empty() ? 0 : ends.front().size(), static_cast<Eigen::Index>(ends.size()));
    for (size_t j = 0; j < ends.size(); ++j) X.col(static_cast<Eigen::Index>(j)) = ends[j];
    double spread = 0.0;
    if (X.cols() > 1)
      spread = std::sqrt((X.colwise() - X.rowwise().mean()).squaredNorm() / static_cast<double>(X.cols()));
    data.scale.push_back(spread > 0.0 ? spread : 1.0);
  }
  return data;
}

std::vector<std::vector<std::vector<int>>> labels_of(const Segmentation& seg) {
  std::vector<std::vector<std::vector<int>>> out;
  for (const auto& f : seg.flows) out.push_back(f.labels);
  return out;
}

// Coincident switches grouped by their names, with their end points.
struct Moment {
  SwitchKey key;
  std::vector<int> events;            // indices into the switches
  std::set<int> demos;                // where they occur
  std::vector<Eigen::VectorXd> mean;  // mean end points: [0] before a, [1] after a, [2] before b, [3] after b
};
struct Moments {
  std::vector<CoincidentSwitch> switches;
  std::vector<std::vector<Eigen::VectorXd>> points;  // [switch]: the four end points
  std::vector<Moment> moments;                       // most demonstrations first, then first occurrence
  std::map<SwitchKey, int> by_key;                   // index into moments
  double concentration = 0.0;                        // sum over moments of demonstrations^2
};

Moments find_moments(const DemoSet& set, const Segmentation& seg, const PassData& data, double window_s) {
  Moments out;
  out.switches = coincident_switches(set, labels_of(seg), window_s);
  std::map<SwitchKey, Moment> grouped;
  std::vector<SwitchKey> order;
  for (size_t e = 0; e < out.switches.size(); ++e) {
    const CoincidentSwitch& s = out.switches[e];
    std::vector<Eigen::VectorXd> p;
    for (const auto& [flow, change] : {std::pair{s.flow_a, s.a}, std::pair{s.flow_b, s.b}}) {
      const Runs r =
          runs_around(seg.flows[static_cast<size_t>(flow)].labels[static_cast<size_t>(s.demo)], change.sample);
      p.push_back(end_point(set, data, flow, s.demo, r.before_begin, r.change));
      p.push_back(end_point(set, data, flow, s.demo, r.change, r.after_end));
    }
    out.points.push_back(std::move(p));
    Moment& g = grouped[key_of(s)];
    if (g.events.empty()) {
      g.key = key_of(s);
      order.push_back(g.key);
    }
    g.events.push_back(static_cast<int>(e));
    g.demos.insert(s.demo);
  }
  for (const SwitchKey& k : order) {
    Moment g = grouped[k];
    for (int i = 0; i < 4; ++i) {
      Eigen::VectorXd sum =
          Eigen::VectorXd::Zero(out.points[static_cast<size_t>(g.events[0])][static_cast<size_t>(i)].size());
      for (int e : g.events) sum += out.points[static_cast<size_t>(e)][static_cast<size_t>(i)];
      g.mean.push_back(sum / static_cast<double>(g.events.size()));
    }
    out.concentration += static_cast<double>(g.demos.size() * g.demos.size());
    out.moments.push_back(std::move(g));
  }
  std::stable_sort(out.moments.begin(), out.moments.end(),
                   [](const Moment& x, const Moment& y) { return x.demos.size() > y.demos.size(); });
  for (size_t i = 0; i < out.moments.size(); ++i) out.by_key[out.moments[i].key] = static_cast<int>(i);
  return out;
}

// Gives one label change the names `from` -> `to`: the run before it becomes `from`, the run after
// it `to` (runs of the same MP beside them merge with them).
void rename_runs(std::vector<int>& labels, int change, int from, int to) {
  const Runs r = runs_around(labels, change);
  std::fill(labels.begin() + r.before_begin, labels.begin() + r.change, from);
  std::fill(labels.begin() + r.change, labels.begin() + r.after_end, to);
}

// Moves the label change at `change` of `labels` to sample `target`, if the runs on both sides keep
// at least one sample.
bool move_change(std::vector<int>& labels, int change, int target) {
  if (target == change) return true;
  const Runs r = runs_around(labels, change);
  if (target <= r.before_begin || target >= r.after_end) return false;
  if (target < change) {
    std::fill(labels.begin() + target, labels.begin() + change, labels[static_cast<size_t>(change)]);
  } else {
    std::fill(labels.begin() + change, labels.begin() + target, labels[static_cast<size_t>(change - 1)]);
  }
  return true;
}

int required_demos(const SyncPassConfig& config, int demos) {
  return std::max(2, static_cast<int>(std::ceil(config.min_support * demos - 1e-9)));
}

// Unification: a coincident switch whose names occur in no more demonstrations than those of a
// moment it resembles (ranked before it: more demonstrations, or as many and seen first) (every one of its four end
// points within goal_tolerance x the flow's scale of that moment's mean), and whose demonstration does not already show
// that moment, takes that moment's names. Greedy: the closest candidate that raises the concentration (sum over named
// moments of demonstrations^2) is applied, then the moments are found again; so every step makes
// the naming strictly more consistent and the loop ends.
int unify(const DemoSet& set, Segmentation& seg, const PassData& data, const SyncPassConfig& config) {
  int unified = 0;
  std::set<std::pair<SwitchKey, std::tuple<int, int, int>>> rejected;  // (target names, (demo, sample a, sample b))
  for (;;) {
    const Moments found = find_moments(set, seg, data, config.window_s);
    struct Candidate {
      double distance;
      int event, target;
    };
    std::vector<Candidate> candidates;
    for (size_t e = 0; e < found.switches.size(); ++e) {
      const CoincidentSwitch& s = found.switches[e];
      const int own = found.by_key.at(key_of(s));
      for (int g = 0; g < own; ++g) {
        const Moment& target = found.moments[static_cast<size_t>(g)];
        if (std::get<0>(target.key) != s.flow_a || std::get<1>(target.key) != s.flow_b) continue;
        if (target.demos.count(s.demo) != 0) continue;
        double distance = 0.0;
        for (int i = 0; i < 4; ++i) {
          const double scale = data.scale[static_cast<size_t>(i < 2 ? s.flow_a : s.flow_b)];
          distance = std::max(
              distance, (found.points[e][static_cast<size_t>(i)] - target.mean[static_cast<size_t>(i)]).norm() / scale);
        }
        if (distance <= config.goal_tolerance) candidates.push_back({distance, static_cast<int>(e), g});
      }
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& x, const Candidate& y) { return x.distance < y.distance; });
    bool applied = false;
    for (const Candidate& c : candidates) {
      const CoincidentSwitch& s = found.switches[static_cast<size_t>(c.event)];
      const SwitchKey& names = found.moments[static_cast<size_t>(c.target)].key;
      const auto id = std::pair{names, std::tuple{s.demo, s.a.sample, s.b.sample}};
      if (rejected.count(id) != 0) continue;
      Segmentation trial = seg;
      rename_runs(trial.flows[static_cast<size_t>(s.flow_a)].labels[static_cast<size_t>(s.demo)], s.a.sample,
                  std::get<2>(names), std::get<3>(names));
      rename_runs(trial.flows[static_cast<size_t>(s.flow_b)].labels[static_cast<size_t>(s.demo)], s.b.sample,
                  std::get<4>(names), std::get<5>(names));
      if (find_moments(set, trial, data, config.window_s).concentration > found.concentration) {
        seg = std::move(trial);
        ++unified;
        applied = true;
        break;
      }
      rejected.insert(id);
    }
    if (!applied) return unified;
  }
}

// Snapping: both label changes of a coincident switch whose moment recurs (in enough
// demonstrations) and whose changes are at most snap_window_s apart move to the sample nearest the
// mean of their times (ties: the earlier), where neither flow loses a run by it.
int snap(const DemoSet& set, Segmentation& seg, const PassData& data, const SyncPassConfig& config) {
  const int need = required_demos(config, static_cast<int>(set.demos.size()));
  const Moments found = find_moments(set, seg, data, config.window_s);
  int snapped = 0;
  for (const CoincidentSwitch& s : found.switches) {
    if (s.a.sample == s.b.sample) continue;
    if (static_cast<int>(found.moments[static_cast<size_t>(found.by_key.at(key_of(s)))].demos.size()) < need) continue;
    const Eigen::VectorXd& t = set.demos[static_cast<size_t>(s.demo)].t;
    if (std::abs(t[s.a.sample] - t[s.b.sample]) > config.snap_window_s + 1e-9) continue;
    const double mid = 0.5 * (t[s.a.sample] + t[s.b.sample]);
    int target = std::min(s.a.sample, s.b.sample);
    for (int i = target; i <= std::max(s.a.sample, s.b.sample); ++i)
      if (std::abs(t[i] - mid) < std::abs(t[target] - mid) - 1e-12) target = i;
    auto& la = seg.flows[static_cast<size_t>(s.flow_a)].labels[static_cast<size_t>(s.demo)];
    auto& lb = seg.flows[static_cast<size_t>(s.flow_b)].labels[static_cast<size_t>(s.demo)];
    std::vector<int> na = la, nb = lb;
    if (move_change(na, s.a.sample, target) && move_change(nb, s.b.sample, target)) {
      la = std::move(na);
      lb = std::move(nb);
      ++snapped;
    }
  }
  return snapped;
}

}  // namespace

SyncPassReport sync_pass(const DemoSet& set, Segmentation& seg, const SyncPassConfig& config) {
  SyncPassReport report;
  if (!config.enabled || seg.flows.size() < 2) return report;
  const PassData data = pass_data(set, seg);
  report.coincident = static_cast<int>(coincident_switches(set, labels_of(seg), config.window_s).size());
  report.unified = unify(set, seg, data, config);
  if (config.snap) report.snapped = snap(set, seg, data, config);
  return report;
}

}  // namespace seqsync
