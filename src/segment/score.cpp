// Scores of a segmentation against a reference: matching, accuracy, timing, boundary F1.
#include "seqsync/segment/score.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "seqsync/data/error.hpp"
#include "seqsync/segment/matching.hpp"

namespace seqsync {

std::string check(const ScoreConfig& config) {
  if (!(config.tolerance >= 0.0 && config.tolerance <= 1e6))
    return "tolerance must be a non-negative number of seconds";
  return "";
}

namespace {

// Samples where the label changes (the first sample with the new label).
std::vector<int> boundaries(const std::vector<int>& labels) {
  std::vector<int> out;
  for (size_t i = 1; i < labels.size(); ++i)
    if (labels[i] != labels[i - 1]) out.push_back(static_cast<int>(i));
  return out;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t h = v.size() / 2;
  return v.size() % 2 == 1 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

}  // namespace

DemoSet merge_rest(const DemoSet& set, const std::string& rest_label) {
  DemoSet out = set;
  for (size_t c = 0; c < set.mp_names.size(); ++c) {
    const auto& names = set.mp_names[c];
    const auto it = std::find(names.begin(), names.end(), rest_label);
    if (it == names.end()) continue;
    const int rest = static_cast<int>(it - names.begin());
    for (auto& demo : out.demos) {
      if (demo.labels.size() <= c) continue;
      std::vector<int>& l = demo.labels[c];
      int previous = -1;
      for (int& id : l) {
        if (id == rest && previous >= 0) id = previous;
        if (id != rest) previous = id;
      }
      // A leading rest takes the first MP after it.
      const auto first = std::find_if(l.begin(), l.end(), [rest](int id) { return id != rest; });
      if (first != l.end()) std::fill(l.begin(), first, *first);
    }
  }
  return out;
}

SegmentationScore score_segmentation(const DemoSet& found, const DemoSet& given_reference, const ScoreConfig& config,
                                     const std::string& found_where, const std::string& reference_where) {
  require_labelled(found, found_where, 1);
  require_labelled(given_reference, reference_where, 1);
  const DemoSet merged = config.rest_label.empty() ? DemoSet() : merge_rest(given_reference, config.rest_label);
  const DemoSet& reference = config.rest_label.empty() ? given_reference : merged;
  // Pair demonstrations by file name.
  std::map<std::string, int> ref_index;
  for (size_t m = 0; m < reference.demos.size(); ++m) ref_index[reference.demos[m].name] = static_cast<int>(m);
  std::vector<int> pair(found.demos.size());
  for (size_t m = 0; m < found.demos.size(); ++m) {
    const Demonstration& d = found.demos[m];
    const auto it = ref_index.find(d.name);
    if (it == ref_index.end())
      throw InputError(reference_where, 0, "no demonstration " + d.name + " (found in " + found_where + ")");
    const Demonstration& r = reference.demos[static_cast<size_t>(it->second)];
    if (r.num_samples() != d.num_samples())
      throw InputError(reference_where, 0,
                       d.name + ": " + std::to_string(r.num_samples()) + " samples, but " +
                           std::to_string(d.num_samples()) + " in " + found_where);
    for (int i = 0; i < d.num_samples(); ++i) {
      if (std::abs(r.t[i] - d.t[i]) > 1e-9 * (1.0 + std::abs(d.t[i])))
        throw InputError(reference_where, 0,
                         d.name + ": sample times differ from " + found_where + " at sample " + std::to_string(i));
    }
    pair[m] = it->second;
  }
  if (reference.demos.size() != found.demos.size()) {
    for (const auto& r : reference.demos) {
      bool present = false;
      for (const auto& d : found.demos) present = present || d.name == r.name;
      if (!present)
        throw InputError(found_where, 0, "no demonstration " + r.name + " (found in " + reference_where + ")");
    }
  }

  SegmentationScore out;
  out.tolerance = config.tolerance;
  for (size_t c = 0; c < found.task.flows.size(); ++c) {
    const std::string& name = found.task.flows[c].name;
    const int rc = reference.task.flow_index(name);
    if (rc < 0) throw InputError(reference_where, 0, "no flow '" + name + "' (found in " + found_where + ")");
    FlowScore fs;
    fs.flow = name;

    // Accuracy after the optimal one-to-one matching of MP names by shared samples.
    const auto K = static_cast<Eigen::Index>(found.mp_names[c].size());
    const auto R = static_cast<Eigen::Index>(reference.mp_names[static_cast<size_t>(rc)].size());
    Eigen::MatrixXd shared = Eigen::MatrixXd::Zero(K, R);
    double total = 0.0;
    for (size_t m = 0; m < found.demos.size(); ++m) {
      const auto& fl = found.demos[m].labels[c];
      const auto& rl = reference.demos[static_cast<size_t>(pair[m])].labels[static_cast<size_t>(rc)];
      for (size_t i = 0; i < fl.size(); ++i) shared(fl[i], rl[i]) += 1.0;
      total += static_cast<double>(fl.size());
    }
    fs.match = hungarian_assignment(shared);
    fs.accuracy = total > 0.0 ? assignment_weight(shared, fs.match) / total : 1.0;

    // Timing and boundaries, demonstration by demonstration.
    std::vector<double> errors;
    for (size_t m = 0; m < found.demos.size(); ++m) {
      const Demonstration& d = found.demos[m];
      const std::vector<int> fb = boundaries(d.labels[c]);
      const std::vector<int> rb =
          boundaries(reference.demos[static_cast<size_t>(pair[m])].labels[static_cast<size_t>(rc)]);
      fs.found_boundaries += static_cast<int>(fb.size());
      fs.reference_boundaries += static_cast<int>(rb.size());
      const double duration = d.t[d.num_samples() - 1] - d.t[0];
      std::vector<std::tuple<double, size_t, size_t>> close;  // (distance, reference, found)
      for (size_t a = 0; a < rb.size(); ++a) {
        double nearest = duration;
        for (size_t b = 0; b < fb.size(); ++b) {
          const double e = std::abs(d.t[rb[a]] - d.t[fb[b]]);
          nearest = std::min(nearest, e);
          if (e <= config.tolerance + 1e-12) close.emplace_back(e, a, b);
        }
        errors.push_back(nearest);
      }
      std::sort(close.begin(), close.end());
      std::vector<bool> ref_used(rb.size(), false), found_used(fb.size(), false);
      for (const auto& [e, a, b] : close) {
        if (ref_used[a] || found_used[b]) continue;
        ref_used[a] = found_used[b] = true;
        ++fs.matched_boundaries;
      }
    }
    fs.timing.count = static_cast<int>(errors.size());
    if (!errors.empty()) {
      double sum = 0.0;
      for (double e : errors) sum += e;
      fs.timing.mean = sum / static_cast<double>(errors.size());
      fs.timing.median = median_of(errors);
      fs.timing.max = *std::max_element(errors.begin(), errors.end());
    }
    if (fs.found_boundaries > 0) fs.precision = static_cast<double>(fs.matched_boundaries) / fs.found_boundaries;
    if (fs.reference_boundaries > 0) fs.recall = static_cast<double>(fs.matched_boundaries) / fs.reference_boundaries;
    fs.f1 = fs.precision + fs.recall > 0.0 ? 2.0 * fs.precision * fs.recall / (fs.precision + fs.recall) : 0.0;
    out.flows.push_back(std::move(fs));
  }
  return out;
}

std::string matched_name(const DemoSet& reference, const FlowScore& score, int k) {
  const int rc = reference.task.flow_index(score.flow);
  if (rc < 0 || k < 0 || k >= static_cast<int>(score.match.size()) || score.match[static_cast<size_t>(k)] < 0)
    return "";
  return reference.mp_names[static_cast<size_t>(rc)][static_cast<size_t>(score.match[static_cast<size_t>(k)])];
}

DemoSet named_after(const DemoSet& found, const DemoSet& reference, const SegmentationScore& score) {
  DemoSet out = found;
  for (size_t c = 0; c < out.mp_names.size(); ++c) {
    std::vector<std::string>& names = out.mp_names[c];
    std::vector<std::string> renamed = names;
    for (size_t k = 0; k < names.size(); ++k) {
      const std::string name = matched_name(reference, score.flows[c], static_cast<int>(k));
      if (!name.empty()) renamed[k] = name;
    }
    // A matched name that is also a found MP's own name would make two MPs one: keep the flow as it was.
    if (std::set<std::string>(renamed.begin(), renamed.end()).size() != renamed.size()) continue;
    if (out.goals) {
      auto& goals = out.goals->flows[out.task.flows[c].name];
      std::map<std::string, MpGoal> renamed_goals;
      for (size_t k = 0; k < names.size(); ++k)
        if (const auto g = goals.find(names[k]); g != goals.end()) renamed_goals[renamed[k]] = g->second;
      goals = std::move(renamed_goals);
    }
    names = std::move(renamed);
  }
  return out;
}

}  // namespace seqsync
