// Algorithm 3 of the thesis: synchronised training of the transition classifiers.
#include "seqsync/learn/learner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <deque>
#include <functional>
#include <limits>

#include "seqsync/data/error.hpp"
#include "seqsync/data/goals.hpp"
#include "seqsync/data/parallel.hpp"
#include "seqsync/data/random.hpp"
#include "seqsync/data/speed.hpp"
#include "seqsync/data/text_fields.hpp"
#include "seqsync/learn/hierarchy.hpp"
#include "seqsync/version.hpp"

namespace seqsync {

std::string check(const LearnerConfig& config) {
  if (std::string s = check(config.classifier); !s.empty()) return s;
  if (std::string s = check(config.sync); !s.empty()) return s;
  if (config.threads < 0) return "threads must be >= 0";
  if (!(config.quiet_tolerance >= 0.0) || config.quiet_tolerance > 10.0) return "quiet tolerance must be in [0, 10]";
  if (!(config.stall_after >= 0.0) || config.stall_after > 3600.0) return "stall-after must be in [0, 3600] s";
  return "";
}

double default_stall_after(const DemoSet& set, const SyncAnalysis& analysis) {
  if (analysis.groups.empty()) return 0.0;
  double longest = 0.0;
  for (const auto& switches : analysis.joint_switches)
    for (const JointSwitch& js : switches) {
      if (js.demo < 0 || js.demo >= static_cast<int>(set.demos.size())) continue;
      const Demonstration& demo = set.demos[static_cast<size_t>(js.demo)];
      for (const auto& [id, sample] : js.members) {
        if (id.is_start() || sample <= 0 || sample >= demo.num_samples()) continue;
        // The MP before the switch: back from the sample before it while the label stays.
        const std::vector<int>& labels = demo.labels[static_cast<size_t>(id.flow)];
        int begin = sample - 1;
        while (begin > 0 && labels[static_cast<size_t>(begin - 1)] == labels[static_cast<size_t>(sample - 1)]) --begin;
        longest = std::max(longest, demo.t[sample] - demo.t[begin]);
      }
    }
  return std::max(3.0 * longest, kMinStallAfter);
}

std::vector<int> classifier_features(const Task& task, int flow, bool global) {
  std::vector<int> f;
  if (global) {
    for (int i = 0; i < static_cast<int>(task.features.size()); ++i) f.push_back(i);
  } else {
    const FlowSpec& spec = task.flows[flow];
    f = spec.controls;
    f.insert(f.end(), spec.contacts.begin(), spec.contacts.end());
    std::sort(f.begin(), f.end());
    f.erase(std::unique(f.begin(), f.end()), f.end());
  }
  // Commands echo the executor's own decision in closed loop: no classifier reads them.
  for (const FlowSpec& spec : task.flows)
    for (int c : spec.commands) f.erase(std::remove(f.begin(), f.end(), c), f.end());
  return f;
}

namespace {

// The occurrence of the transition that leaves segment `s` of node `mp`, or nullptr for the last
// segment of a demonstration.
const Transition* leaving_transition(const SequenceGraph& g, int mp, const SampleRange& s,
                                     const TransitionOccurrence** occurrence) {
  for (const auto& t : g.transitions) {
    if (t.id.from != mp) continue;
    for (const TransitionOccurrence& o : t.in_demo(s.demo)) {
      if (o.before.begin == s.begin && o.before.end == s.end) {
        *occurrence = &o;
        return &t;
      }
    }
  }
  return nullptr;
}

// Whether `from` can be reached again from `to` along observed edges: the edge closes a loop.
bool closes_loop(const SequenceGraph& g, int from, int to) {
  std::vector<bool> seen(g.nodes.size(), false);
  std::vector<int> stack{to};
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    if (n == from) return true;
    if (seen[n]) continue;
    seen[n] = true;
    for (int s : g.nodes[n].successors) stack.push_back(s);
  }
  return false;
}

// The occurrence of `id` in demonstration `demo` whose first sample is `sample`, or nullptr.
const TransitionOccurrence* occurrence_at(const std::vector<SequenceGraph>& graphs, const TransitionId& id, int demo,
                                          int sample) {
  const Transition* t = graphs[id.flow].find(id);
  if (t == nullptr) return nullptr;
  for (const TransitionOccurrence& o : t->in_demo(demo))
    if (o.sample == sample) return &o;
  return nullptr;
}

}  // namespace

NodeTrainingData node_training_data(const SequenceGraph& g, int node, const std::vector<SequenceGraph>& graphs,
                                    const SyncAnalysis* analysis) {
  NodeTrainingData out;
  const SequenceNode& n = g.nodes[node];
  std::vector<int> loop_of(g.nodes.size(), -1);  // per successor: 1 when the edge closes a loop
  for (const SampleRange& segment : n.segments) {
    const TransitionOccurrence* occ = nullptr;
    const Transition* leaving = leaving_transition(g, node, segment, &occ);
    if (leaving == nullptr) {
      // The flow ends the demonstration in this MP: it stays.
      out.ranges.push_back(segment);
      out.classes.push_back(kStay);
      out.quiet_head.push_back(0);
      continue;
    }
    const int k = 1 + static_cast<int>(std::find(n.successors.begin(), n.successors.end(), leaving->id.to) -
                                       n.successors.begin());
    SampleRange before = occ->before;
    SampleRange after = occ->after;
    const int group = analysis != nullptr ? analysis->group_of(leaving->id) : -1;
    const JointSwitch* joint =
        group >= 0 ? analysis->joint_switch(group, leaving->id, segment.demo, occ->sample) : nullptr;
    if (joint != nullptr) {
      // Replace this transition's data by that of the member that switches last in this joint
      // switch, so every member learns the same boundary from the same samples. Ties go to the
      // first member in group order, so every member picks the same one. The stay data reach
      // back to the earliest start of any member's pre-MP: all of it precedes the joint switch,
      // and it covers the states where a partner is still on its way. An occurrence its partners
      // do not share (a partial-support group) keeps its own data.
      const TransitionOccurrence* latest = nullptr;
      int earliest_begin = before.begin;
      for (const TransitionId& member : analysis->groups[group]) {
        if (member.is_start()) continue;
        for (const auto& [id, sample] : joint->members) {
          if (!(id == member)) continue;
          const TransitionOccurrence* o = occurrence_at(graphs, id, segment.demo, sample);
          if (o == nullptr) continue;
          if (latest == nullptr || o->time > latest->time) latest = o;
          earliest_begin = std::min(earliest_begin, o->before.begin);
        }
      }
      if (latest != nullptr) {
        before = {segment.demo, earliest_begin, latest->before.end};
        after = latest->after;
      }
    }
    // In a loop the next MP's states overlap this MP's own (a Pull covers the ground of the Push
    // before it): only the state at the switch says "switch" (node_samples keeps its quiet head).
    const int to = leaving->id.to;
    if (loop_of[static_cast<size_t>(to)] < 0) loop_of[static_cast<size_t>(to)] = closes_loop(g, node, to) ? 1 : 0;
    const bool loop = loop_of[static_cast<size_t>(to)] == 1;
    out.ranges.push_back(before);
    out.classes.push_back(kStay);
    out.quiet_head.push_back(0);
    out.ranges.push_back(after);
    out.classes.push_back(k);
    out.quiet_head.push_back(loop ? 1 : 0);
  }
  return out;
}

std::vector<LabelWarning> suspicious_labels(const DemoSet& set) {
  std::vector<LabelWarning> out;
  if (!set.labelled()) return out;
  const int num_demos = static_cast<int>(set.demos.size());
  for (size_t c = 0; c < set.task.flows.size() && c < set.mp_names.size(); ++c) {
    const size_t num_mps = set.mp_names[c].size();
    std::vector<int> longest(num_mps, 0), demos_with(num_mps, 0);
    std::vector<int> first_demo(num_mps, -1), first_sample(num_mps, -1);
    for (int d = 0; d < num_demos; ++d) {
      const std::vector<int>& labels = set.demos[static_cast<size_t>(d)].labels[c];
      std::vector<bool> seen(num_mps, false);
      for (size_t i = 0; i < labels.size();) {
        size_t end = i;
        while (end < labels.size() && labels[end] == labels[i]) ++end;
        const auto mp = static_cast<size_t>(labels[i]);
        if (mp < num_mps) {
          longest[mp] = std::max(longest[mp], static_cast<int>(end - i));
          if (!seen[mp]) ++demos_with[mp];
          seen[mp] = true;
          if (first_demo[mp] < 0) {
            first_demo[mp] = d;
            first_sample[mp] = static_cast<int>(i);
          }
        }
        i = end;
      }
    }
    for (size_t mp = 0; mp < num_mps; ++mp) {
      if (first_demo[mp] < 0) continue;
      std::string problem;
      if (longest[mp] < kMinMpSamples)
        problem = "lasts at most " + counted(longest[mp], "sample") + " (a real MP lasts at least " +
                  std::to_string(kMinMpSamples) + ")";
      else if (demos_with[mp] == 1 && num_demos >= kMinDemosForRareMp)
        problem = "occurs in 1 of " + std::to_string(num_demos) + " demonstrations";
      if (problem.empty()) continue;
      out.push_back({set.demos[static_cast<size_t>(first_demo[mp])].name, first_sample[mp] + 2, set.task.flows[c].name,
                     set.mp_names[c][mp], problem});
    }
  }
  return out;
}

SkillModel learn(const DemoSet& set, const LearnerConfig& config, const std::string& where) {
  if (const std::string s = check(config); !s.empty()) throw ConfigError(s);
  require_labelled(set, where, 2);
  const auto graphs = build_sequence_graphs(set);
  const SyncAnalysis analysis = find_sync_points(graphs, static_cast<int>(set.demos.size()), config.sync, where);
  return learn(set, graphs, analysis, config);
}

Eigen::VectorXd noise_levels(const DemoSet& set) {
  const Eigen::Index d = static_cast<Eigen::Index>(set.task.features.size());
  Eigen::VectorXd out = Eigen::VectorXd::Zero(d);
  std::vector<double> diffs;
  for (Eigen::Index f = 0; f < d; ++f) {
    diffs.clear();
    for (const auto& demo : set.demos)
      for (Eigen::Index i = 1; i < demo.F.cols(); ++i) diffs.push_back(std::abs(demo.F(f, i) - demo.F(f, i - 1)));
    if (diffs.empty()) continue;
    const auto mid = diffs.begin() + static_cast<std::ptrdiff_t>(diffs.size() / 2);
    std::nth_element(diffs.begin(), mid, diffs.end());
    out[f] = *mid * 1.4826 / std::sqrt(2.0);
  }
  return out;
}

LabelledSamples node_samples(const DemoSet& set, const NodeTrainingData& input, const std::vector<int>& features,
                             const LearnerConfig& lc, const FeatureScaling& spread, const Eigen::VectorXd* noise) {
  // The quiet tolerance per feature.
  std::vector<double> tol(set.task.features.size(), 0.0);
  for (int f : features) {
    tol[static_cast<size_t>(f)] = lc.quiet_tolerance * spread.scale[f];
    if (noise != nullptr && lc.quiet_tolerance > 0.0)
      tol[static_cast<size_t>(f)] = std::max(tol[static_cast<size_t>(f)], 6.0 * (*noise)[f]);
  }
  const auto quiet_between = [&](const Eigen::MatrixXd& A, Eigen::Index i, const Eigen::MatrixXd& B, Eigen::Index j) {
    for (int f : features)
      if (!(std::abs(A(f, i) - B(f, j)) <= tol[static_cast<size_t>(f)])) return false;
    return true;
  };
  // Quiet heads first: a range so marked keeps its first sample and those quiet relative to it.
  NodeTrainingData data = input;
  for (size_t r = 0; r < data.ranges.size() && r < data.quiet_head.size(); ++r) {
    if (data.quiet_head[r] == 0 || data.ranges[r].size() == 0) continue;
    SampleRange& range = data.ranges[r];
    const Eigen::MatrixXd& F = set.demos[range.demo].F;
    int end = range.begin + 1;
    while (end < range.end && quiet_between(F, end, F, range.begin)) ++end;
    range.end = end;
  }
  int n = 0;
  for (const auto& r : data.ranges) n += r.size();
  Eigen::MatrixXd X(static_cast<Eigen::Index>(set.task.features.size()), n);
  std::vector<int> y;
  y.reserve(n);
  SamplePhase phase{std::vector<double>(static_cast<size_t>(n), NAN), std::vector<int>(static_cast<size_t>(n), kStay)};
  int col = 0;
  for (size_t r = 0; r < data.ranges.size(); ++r) {
    const SampleRange& range = data.ranges[r];
    const Eigen::MatrixXd& F = set.demos[range.demo].F;
    X.middleCols(col, range.size()) = F.middleCols(range.begin, range.size());
    y.insert(y.end(), range.size(), data.classes[r]);
    const bool switch_follows = r + 1 < data.ranges.size() && data.classes[r] == kStay &&
                                data.classes[r + 1] != kStay && data.ranges[r + 1].demo == range.demo &&
                                data.ranges[r + 1].begin == range.end;
    if (data.classes[r] == kStay) {
      // The MP's phase over its (stay) range, towards the successor that follows, if any.
      const int last = range.size() - 1;
      for (int k = 0; k <= last; ++k) {
        phase.progress[static_cast<size_t>(col + k)] = last > 0 ? static_cast<double>(k) / last : 1.0;
        phase.toward[static_cast<size_t>(col + k)] = switch_follows ? data.classes[r + 1] : kStay;
      }
    }
    if (switch_follows && lc.quiet_tolerance > 0.0) {
      const int at = range.end;  // the first sample of the new MP
      for (int i = range.end - 1; i > range.begin; --i) {
        if (!quiet_between(F, i, F, at)) break;
        y[static_cast<size_t>(col + (i - range.begin))] = data.classes[r + 1];
      }
    }
    col += range.size();
  }
  if (lc.quiet_tolerance <= 0.0) return {std::move(X), std::move(y), std::move(phase)};

  // A state from which the flow switched in one demonstration (a quiet tail) is a state where
  // switching was demonstrated; stay samples indistinguishable from it (another demonstration
  // waited there, e.g. for the other hand to go first) are dropped, so the classifier can switch.
  std::vector<int> tail;
  for (int i = 0; i < n; ++i)
    if (y[static_cast<size_t>(i)] != kStay) tail.push_back(i);
  std::vector<int> owner(static_cast<size_t>(n));  // which range a column came from
  for (size_t r = 0, c = 0; r < data.ranges.size(); ++r)
    for (int k = 0; k < data.ranges[r].size(); ++k) owner[c++] = static_cast<int>(r);
  std::vector<int> quiet_switch;  // relabelled columns: their range's class was stay
  for (int i : tail)
    if (data.classes[static_cast<size_t>(owner[static_cast<size_t>(i)])] == kStay) quiet_switch.push_back(i);
  if (quiet_switch.empty()) return {std::move(X), std::move(y), std::move(phase)};
  // At most 200 reference states, evenly spaced, bound the cost.
  std::vector<int> refs;
  const size_t stride = std::max<size_t>(1, quiet_switch.size() / 200);
  for (size_t k = 0; k < quiet_switch.size(); k += stride) refs.push_back(quiet_switch[k]);
  // A stay sample is compared only with the references whose first feature is within that
  // feature's tolerance of its own, which quiet_between requires: with the references sorted by
  // it, they are one run, found by bisection (|x - r| rounded is monotone on each side of x). The
  // same samples are dropped as by comparing with all, in a fraction of the time.
  const int first = features.empty() ? -1 : features.front();
  if (first >= 0) std::stable_sort(refs.begin(), refs.end(), [&](int a, int b) { return X(first, a) < X(first, b); });
  std::vector<int> keep;
  keep.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    bool drop = false;
    if (y[static_cast<size_t>(i)] == kStay) {
      auto begin = refs.begin(), end = refs.end();
      if (first >= 0) {
        const double x = X(first, i), t = tol[static_cast<size_t>(first)];
        const auto near = [&](int j) { return std::abs(x - X(first, j)) <= t; };
        begin = std::partition_point(begin, end, [&](int j) { return X(first, j) < x && !near(j); });
        end = std::partition_point(begin, end, [&](int j) { return X(first, j) <= x || near(j); });
      }
      for (auto it = begin; it != end; ++it) {
        const int j = *it;
        if (owner[static_cast<size_t>(j)] == owner[static_cast<size_t>(i)]) continue;
        if (quiet_between(X, i, X, j)) {
          drop = true;
          break;
        }
      }
    }
    if (!drop) keep.push_back(i);
  }
  if (static_cast<int>(keep.size()) == n) return {std::move(X), std::move(y), std::move(phase)};
  Eigen::MatrixXd Xk(X.rows(), static_cast<Eigen::Index>(keep.size()));
  std::vector<int> yk;
  SamplePhase pk;
  yk.reserve(keep.size());
  for (size_t k = 0; k < keep.size(); ++k) {
    Xk.col(static_cast<Eigen::Index>(k)) = X.col(keep[k]);
    yk.push_back(y[static_cast<size_t>(keep[k])]);
    pk.progress.push_back(phase.progress[static_cast<size_t>(keep[k])]);
    pk.toward.push_back(phase.toward[static_cast<size_t>(keep[k])]);
  }
  return {std::move(Xk), std::move(yk), std::move(pk)};
}

namespace {

TransitionClassifier train_on(const DemoSet& set, const NodeTrainingData& data, const std::vector<int>& features,
                              const LearnerConfig& lc, std::uint64_t seed, const FeatureScaling& spread,
                              const Eigen::VectorXd& noise, const FeatureScaling* scaling) {
  const LabelledSamples s = node_samples(set, data, features, lc, spread, &noise);
  return train_classifier(s.X, s.y, features, lc.classifier, seed, scaling, &s.phase);
}

// The mean and spread of every feature over all samples of the set; with `metric`, the positions
// share one spread (ClassifierConfig::metric_positions).
FeatureScaling set_scaling(const DemoSet& set, bool metric) {
  std::vector<const Eigen::MatrixXd*> demos;
  for (const auto& d : set.demos) demos.push_back(&d.F);
  FeatureScaling s = fit_feature_scaling(demos, static_cast<Eigen::Index>(set.task.features.size()));
  if (!metric) return s;
  std::vector<bool> contact(set.task.features.size(), false);
  for (const FlowSpec& f : set.task.flows)
    for (int c : f.contacts) contact[static_cast<size_t>(c)] = true;
  std::vector<int> positions;
  for (size_t f = 0; f < set.task.features.size(); ++f) {
    const std::string& name = set.task.features[f];
    const bool axis = name.size() > 2 && name[name.size() - 2] == '.' &&
                      (name.back() == 'x' || name.back() == 'y' || name.back() == 'z');
    if (axis && !contact[f]) positions.push_back(static_cast<int>(f));
  }
  double sum = 0.0;
  for (int f : positions) sum += s.scale[f] * s.scale[f];
  if (!positions.empty()) {
    const double common = std::sqrt(sum / static_cast<double>(positions.size()));
    for (int f : positions) s.scale[f] = common;
  }
  return s;
}

// A classifier not trained yet: terminal, reading the global state (every higher-level and
// phase classifier does, as in the implicit approach).
TransitionClassifier untrained(const Task& task) {
  TransitionClassifier c;
  c.kind = ClassifierKind::terminal;
  c.features = classifier_features(task, 0, true);
  return c;
}

// One classifier to train: a flow node of the training plan, a combination, a phase, or a flow's
// MP within a phase (index: the plan entry, combination or phase).
struct Job {
  enum Kind { flow_node, combination, phase, phase_mp } kind;
  int index, flow, mp;             // phase_mp: flow and the position in the phase flow's mps
  const NodeTrainingData* data{};  // its training data, before the labelling rules
  double cost = 0.0;               // expected_cost of its data, for the order of the jobs
};

// A job's expected share of the training time, to start the longest first: the square of the
// samples its classifier keeps (each class at most `cap`), as its kernel tables and solver grow.
double expected_cost(const NodeTrainingData& data, int cap) {
  std::vector<std::pair<int, long long>> per_class;
  for (size_t r = 0; r < data.ranges.size(); ++r) {
    auto it =
        std::find_if(per_class.begin(), per_class.end(), [&](const auto& c) { return c.first == data.classes[r]; });
    if (it == per_class.end()) it = per_class.insert(per_class.end(), {data.classes[r], 0});
    it->second += data.ranges[r].size();
  }
  double kept = 0.0;
  for (const auto& c : per_class) kept += static_cast<double>(cap > 0 ? std::min<long long>(c.second, cap) : c.second);
  return kept * kept;
}

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// Per feature the smallest and largest finite value over every sample of the set (0, 0 for a
// feature without any).
void training_range(const DemoSet& set, std::vector<double>& lo, std::vector<double>& hi) {
  const size_t d = set.task.features.size();
  lo.assign(d, std::numeric_limits<double>::infinity());
  hi.assign(d, -std::numeric_limits<double>::infinity());
  for (const auto& demo : set.demos)
    for (Eigen::Index i = 0; i < demo.F.cols(); ++i)
      for (size_t f = 0; f < d; ++f) {
        const double v = demo.F(static_cast<Eigen::Index>(f), i);
        if (!std::isfinite(v)) continue;
        lo[f] = std::min(lo[f], v);
        hi[f] = std::max(hi[f], v);
      }
  for (size_t f = 0; f < d; ++f)
    if (lo[f] > hi[f]) lo[f] = hi[f] = 0.0;
}

}  // namespace

// ---- goal estimation ----

MpGoal estimate_goal(const DemoSet& set, const SequenceGraph& g, const SequenceNode& n) {
  const std::vector<int>& controls = set.task.flows[g.flow].controls;
  if (set.goals) {
    if (const MpGoal* learned = set.goals->find(g.flow_name, g.mp_names[n.mp])) return *learned;
  }
  // Where the flow came to rest in each segment, in every frame the Segmenter offers: the world,
  // then relative to each object's position at the segment's start; the frame by the same rule.
  const std::vector<std::string> objects = object_frames(set.task, g.flow);
  const auto D = static_cast<Eigen::Index>(controls.size());
  const auto N = static_cast<Eigen::Index>(n.segments.size());
  std::vector<std::array<int, 3>> object_xyz;
  for (const std::string& o : objects)
    object_xyz.push_back(
        {set.task.feature_index(o + ".x"), set.task.feature_index(o + ".y"), set.task.feature_index(o + ".z")});
  std::vector<Eigen::MatrixXd> points(objects.size() + 1, Eigen::MatrixXd(D, N));
  for (Eigen::Index j = 0; j < N; ++j) {
    const SampleRange& s = n.segments[static_cast<size_t>(j)];
    const Demonstration& demo = set.demos[s.demo];
    const Eigen::VectorXd end = settled_position(demo.t.segment(s.begin, s.size()),
                                                 feature_rows(demo.F.middleCols(s.begin, s.size()), controls));
    points[0].col(j) = end;
    for (size_t f = 0; f < objects.size(); ++f) {
      points[f + 1].col(j) = end;
      for (int axis = 0; axis < 3; ++axis)
        points[f + 1](axis, j) -= demo.F(object_xyz[f][static_cast<size_t>(axis)], s.begin);
    }
  }
  MpGoal goal;
  if (N == 0) {
    goal.goal = Eigen::VectorXd::Zero(D);
    return goal;
  }
  // Object frames exist only for flows whose first three controls are a position (object_frames).
  std::vector<double> spread;  // per frame, the trace of the end points' position covariance
  if (!objects.empty())
    for (const Eigen::MatrixXd& p : points)
      spread.push_back((p.topRows(3).colwise() - p.topRows(3).rowwise().mean()).squaredNorm() / static_cast<double>(N));
  const int frame = choose_frame(spread, kFrameMargin);
  goal.frame = frame == 0 ? "world" : objects[static_cast<size_t>(frame - 1)];
  goal.goal = points[static_cast<size_t>(frame)].rowwise().mean();
  return goal;
}

double estimate_speed(const DemoSet& set, const SequenceGraph& g, const SequenceNode& n) {
  const std::vector<int>& controls = set.task.flows[g.flow].controls;
  std::vector<double> peaks;
  for (const auto& s : n.segments) {
    if (s.size() < kMinSpeedSamples) continue;
    const Demonstration& demo = set.demos[s.demo];
    const Eigen::VectorXd v = flow_speed(demo.t.segment(s.begin, s.size()), demo.F.middleCols(s.begin, s.size()),
                                         controls, kSpeedSmoothing_s);
    peaks.push_back(v.maxCoeff());
  }
  if (peaks.empty()) return 0.0;
  const auto mid = peaks.begin() + static_cast<std::ptrdiff_t>(peaks.size() / 2);
  std::nth_element(peaks.begin(), mid, peaks.end());
  double median = *mid;
  if (peaks.size() % 2 == 0) median = 0.5 * (median + *std::max_element(peaks.begin(), mid));
  return std::max(median, kMinMpSpeed);
}

// ---- feature choice per approach ----

bool reads_global_state(Approach approach, bool leaves_through_sync_group) {
  switch (approach) {
    case Approach::sync:
    case Approach::implicit:
    case Approach::hierarchical:
    case Approach::combination:
      return true;
    case Approach::local:
      return false;
    case Approach::mixed:
      return leaves_through_sync_group;
  }
  return true;
}

// ---- training plan ----

std::vector<TrainingJob> training_plan(const std::vector<SequenceGraph>& graphs, const SyncAnalysis& analysis,
                                       const LearnerConfig& config) {
  std::vector<TrainingJob> plan;
  if (has_higher_level(config.approach)) return plan;  // the higher level decides
  const bool with_sync = uses_sync_points(config.approach);
  for (const auto& g : graphs) {
    for (const auto& n : g.nodes) {
      if (n.successors.empty()) continue;
      TrainingJob job;
      job.flow = g.flow;
      job.node = n.mp;
      if (with_sync) {
        for (const auto& t : g.transitions)
          if (t.id.from == n.mp && job.sync_group < 0) job.sync_group = analysis.group_of(t.id);
      }
      // A node leaving through a sync group trains with the group's seed: members with the same
      // data then get the very same classifier, not just the same data.
      job.seed = job.sync_group >= 0
                     ? derive_seed(config.seed, kSyncGroupSeeds, static_cast<std::uint64_t>(job.sync_group))
                     : derive_seed(config.seed, kNodeSeeds, static_cast<std::uint64_t>(g.flow),
                                   static_cast<std::uint64_t>(n.mp));
      plan.push_back(job);
    }
  }
  return plan;
}

SkillModel learn(const DemoSet& set, const std::vector<SequenceGraph>& graphs, const SyncAnalysis& analysis,
                 const LearnerConfig& config) {
  SkillModel model;
  model.task = set.task;
  model.approach = config.approach;
  model.classifier = config.classifier;
  model.sync = analysis.config;  // the thresholds used (chosen ones for auto)
  model.joint_gate = config.joint_gate;
  model.quiet_tolerance = config.quiet_tolerance;
  model.seed = config.seed;
  if (uses_sync_points(config.approach) && !analysis.groups.empty())
    model.stall_after = config.stall_after > 0.0 ? config.stall_after : default_stall_after(set, analysis);
  model.provenance.seqsync_version = kVersion;
  model.provenance.demonstrations = static_cast<int>(set.demos.size());
  const bool with_sync = uses_sync_points(config.approach);
  if (with_sync) model.sync_groups = analysis.groups;
  if (with_sync && config.order_constraints) model.order_constraints = analysis.order_constraints;

  // Graph structure and each node's features; every classifier starts terminal.
  const std::vector<TrainingJob> plan = training_plan(graphs, analysis, config);
  for (const auto& g : graphs) {
    ModelFlow flow;
    flow.name = g.flow_name;
    int best_initial = 0;
    for (const auto& n : g.nodes) {
      ModelNode node;
      node.mp = g.mp_names[n.mp];
      node.initial_count = n.initial_count;
      node.successors = n.successors;
      if (n.initial_count > g.nodes[best_initial].initial_count) best_initial = n.mp;
      bool in_group = false;
      for (const TrainingJob& job : plan)
        if (job.flow == g.flow && job.node == n.mp) in_group = job.sync_group >= 0;
      node.classifier.kind = ClassifierKind::terminal;
      node.classifier.features = classifier_features(set.task, g.flow, reads_global_state(config.approach, in_group));
      flow.nodes.push_back(std::move(node));
    }
    flow.initial_node = best_initial;
    for (const auto& t : g.transitions)
      flow.transitions.push_back({t.id, t.demonstrations, t.mean_time(), t.max_per_demo});
    model.flows.push_back(std::move(flow));
  }

  // The set-wide statistics and each node's goal and speed depend on the set alone. The scaling
  // and the noise levels are needed by the training, first; the others share the training's pool
  // (below). Each result goes to its own place.
  FeatureScaling scaling;
  Eigen::VectorXd noise;
  const std::vector<std::function<void()>> first = {
      [&] { scaling = set_scaling(set, config.classifier.metric_positions); },
      [&] { noise = noise_levels(set); },
  };
  run_parallel(static_cast<int>(first.size()), config.threads, [&](int i) { first[static_cast<size_t>(i)](); });
  const FeatureScaling* fixed = config.classifier.set_scaling ? &scaling : nullptr;
  std::vector<std::function<void()>> statistics = {
      [&] { model.provenance.input_hash = hex64(content_hash(set)); },
      [&] { training_range(set, model.feature_min, model.feature_max); },
  };
  for (const auto& g : graphs)
    for (const auto& n : g.nodes)
      statistics.push_back([&set, &g, &n, &node = model.flows[g.flow].nodes[n.mp]] {
        const MpGoal goal = estimate_goal(set, g, n);
        node.goal = goal.goal;
        node.goal_frame = goal.frame;
        node.max_speed = estimate_speed(set, g, n);
      });

  // The members of a sync group usually have the very same training data (the group's, on the
  // global state) and the group's seed, so the very same classifier: it is trained once, for the
  // first of them, and copied to the others (same_as: that first plan entry, or -1).
  std::vector<NodeTrainingData> plan_data(plan.size());
  std::vector<int> same_as(plan.size(), -1);
  for (size_t j = 0; j < plan.size(); ++j) {
    const TrainingJob& node = plan[j];
    plan_data[j] = node_training_data(graphs[node.flow], node.node, graphs, with_sync ? &analysis : nullptr);
    const auto& features = model.flows[node.flow].nodes[node.node].classifier.features;
    for (size_t i = 0; i < j && same_as[j] < 0; ++i) {
      const TrainingJob& first = plan[i];
      if (same_as[i] < 0 && first.seed == node.seed && plan_data[i] == plan_data[j] &&
          model.flows[first.flow].nodes[first.node].classifier.features == features)
        same_as[j] = static_cast<int>(i);
    }
  }
  std::vector<Job> jobs;
  for (size_t j = 0; j < plan.size(); ++j)
    if (same_as[j] < 0) jobs.push_back({Job::flow_node, static_cast<int>(j), 0, 0, &plan_data[j]});
  // The higher levels: one classifier per combination or phase on the global state, and per
  // phase and flow the lower level's node classifiers.
  CombinationGraph combinations;
  PhaseGraph phases;
  std::vector<std::vector<NodeTrainingData>> implicit_data;  // [flow][mp]: the lower level's labelling
  std::deque<NodeTrainingData> phase_mp_data;                // each phase_mp job's (stable addresses)
  if (config.approach == Approach::combination) {
    combinations = build_combination_graph(set);
    for (size_t h = 0; h < combinations.combinations.size(); ++h) {
      CombinationNode node;
      node.mps = combinations.combinations[h];
      node.initial_count = combinations.initial_count[h];
      node.successors = combinations.successors[h];
      node.classifier = untrained(set.task);
      if (!node.successors.empty())
        jobs.push_back({Job::combination, static_cast<int>(h), 0, 0, &combinations.training[h]});
      model.combinations.push_back(std::move(node));
      if (combinations.initial_count[h] > combinations.initial_count[model.combination_initial])
        model.combination_initial = static_cast<int>(h);
    }
  }
  if (config.approach == Approach::hierarchical) {
    phases = build_phase_graph(set);
    for (const auto& g : graphs) {
      implicit_data.emplace_back();
      for (const auto& n : g.nodes) implicit_data.back().push_back(node_training_data(g, n.mp, graphs, nullptr));
    }
    for (size_t p = 0; p < phases.phases.size(); ++p) {
      const Phase& phase = phases.phases[p];
      PhaseNode node;
      node.contacts = phase.contacts;
      node.visit = phase.visit;
      node.initial_count = phases.initial_count[p];
      node.successors = phases.successors[p];
      node.classifier = untrained(set.task);
      if (!node.successors.empty()) jobs.push_back({Job::phase, static_cast<int>(p), 0, 0, &phases.training[p]});
      for (size_t c = 0; c < graphs.size(); ++c) {
        PhaseFlow flow;
        flow.entry = phase.entry[c];
        for (int mp : phase.mps[c]) {
          PhaseMp m;
          m.mp = mp;
          PhaseNodeData data = phase_node_data(implicit_data[c][static_cast<size_t>(mp)], graphs[c].nodes[mp], phase);
          m.successors = std::move(data.successors);
          m.classifier = untrained(set.task);
          if (!m.successors.empty()) {
            phase_mp_data.push_back(std::move(data.training));
            jobs.push_back({Job::phase_mp, static_cast<int>(p), static_cast<int>(c), static_cast<int>(flow.mps.size()),
                            &phase_mp_data.back()});
          }
          flow.mps.push_back(std::move(m));
        }
        node.flows.push_back(std::move(flow));
      }
      model.phases.push_back(std::move(node));
      if (phases.initial_count[p] > phases.initial_count[model.phase_initial])
        model.phase_initial = static_cast<int>(p);
    }
  }

  // Training, in parallel, the longest expected first, then the statistics (short) fill the gaps;
  // each result depends only on its job's data and seed.
  for (Job& job : jobs) job.cost = expected_cost(*job.data, config.classifier.max_samples_per_class);
  std::stable_sort(jobs.begin(), jobs.end(), [](const Job& a, const Job& b) { return a.cost > b.cost; });
  const int trainings = static_cast<int>(jobs.size());
  run_parallel(trainings + static_cast<int>(statistics.size()), config.threads, [&](int j) {
    if (j >= trainings) return statistics[static_cast<size_t>(j - trainings)]();
    const Job& job = jobs[static_cast<size_t>(j)];
    const auto train = [&](TransitionClassifier& out, std::uint64_t seed) {
      out = train_on(set, *job.data, out.features, config, seed, scaling, noise, fixed);
    };
    switch (job.kind) {
      case Job::flow_node: {
        const TrainingJob& node = plan[static_cast<size_t>(job.index)];
        train(model.flows[node.flow].nodes[node.node].classifier, node.seed);
        return;
      }
      case Job::combination: {
        const auto h = static_cast<size_t>(job.index);
        train(model.combinations[h].classifier, derive_seed(config.seed, kHierarchySeeds, h));
        return;
      }
      case Job::phase: {
        const auto p = static_cast<size_t>(job.index);
        train(model.phases[p].classifier, derive_seed(config.seed, kPhaseSeeds, p));
        return;
      }
      case Job::phase_mp: {
        const auto p = static_cast<size_t>(job.index);
        PhaseMp& m = model.phases[p].flows[static_cast<size_t>(job.flow)].mps[static_cast<size_t>(job.mp)];
        // The seed stream of (phase, flow, MP): flow and MP share the second word.
        const std::uint64_t flow_mp = (static_cast<std::uint64_t>(job.flow) << 32) | static_cast<std::uint64_t>(m.mp);
        train(m.classifier, derive_seed(config.seed, kPhaseMpSeeds, p, flow_mp));
        return;
      }
    }
  });
  for (size_t j = 0; j < plan.size(); ++j) {
    if (same_as[j] < 0) continue;
    const TrainingJob& first = plan[static_cast<size_t>(same_as[j])];
    model.flows[plan[j].flow].nodes[plan[j].node].classifier = model.flows[first.flow].nodes[first.node].classifier;
  }
  return model;
}

}  // namespace seqsync
