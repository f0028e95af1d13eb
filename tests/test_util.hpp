// Builders for tiny demonstration sets, written inline in tests.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"

namespace seqsync::test {

// A set with one feature per flow ("<flow>.x", its control) and labels given as strings, one
// character per sample and MP (e.g. "AAABBB"): sample i is at t = i * dt.
// flows: names in task order; demos[m][c]: the label string of flow c in demonstration m.
inline DemoSet labelled_set(const std::vector<std::string>& flows, const std::vector<std::vector<std::string>>& demos,
                            double dt = 0.1) {
  DemoSet set;
  set.task.name = "test";
  set.task.rate_hz = 1.0 / dt;
  for (size_t c = 0; c < flows.size(); ++c) {
    set.task.features.push_back(flows[c] + ".x");
    set.task.flows.push_back({flows[c], {static_cast<int>(c)}, {}});
  }
  set.mp_names.resize(flows.size());
  for (size_t m = 0; m < demos.size(); ++m) {
    Demonstration d;
    d.name = "demo_" + std::to_string(m) + ".csv";
    const int n = static_cast<int>(demos[m][0].size());
    d.t.resize(n);
    d.F.setZero(static_cast<Eigen::Index>(flows.size()), n);
    d.labels.resize(flows.size());
    for (int i = 0; i < n; ++i) d.t[i] = i * dt;
    for (size_t c = 0; c < flows.size(); ++c) {
      for (int i = 0; i < n; ++i) {
        d.labels[c].push_back(set.intern_mp(static_cast<int>(c), std::string(1, demos[m][c][i])));
        d.F(static_cast<Eigen::Index>(c), i) = static_cast<double>(demos[m][c][i] - 'A');
      }
    }
    set.demos.push_back(std::move(d));
  }
  return set;
}

// A label string: `first` for `n1` samples, then `second` up to `n` samples.
inline std::string switch_at(char first, char second, int n1, int n) {
  return std::string(n1, first) + std::string(n - n1, second);
}

// The MPs flow c of demonstration d runs, in order (consecutive repeats once).
inline std::vector<std::string> mp_order(const DemoSet& set, const Demonstration& d, int c) {
  std::vector<std::string> seq;
  for (int id : d.labels[c])
    if (seq.empty() || seq.back() != set.mp_names[c][id]) seq.push_back(set.mp_names[c][id]);
  return seq;
}

}  // namespace seqsync::test
