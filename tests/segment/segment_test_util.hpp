// Shared checks of the Segmenter tests: segment a labelled set as if unlabelled, score it against
// its own labels (the ground truth) and compare synchronisation points after matching MP names.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "seqsync/segment/score.hpp"
#include "seqsync/segment/segmenter.hpp"
#include "seqsync/sync/sync_points.hpp"

namespace seqsync::test {

// Real recordings live beside the repository (never copied into it): a test that needs them skips
// when they are absent, except in CI (CI=true), where their absence is a failure.
inline bool real_data_available(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return true;
  const char* ci = std::getenv("CI");
  if (ci != nullptr && std::string(ci) == "true") ADD_FAILURE() << "CI=true but " << path << " is missing";
  return false;
}

// Synchronisation points as "flow: from -> to" pairs, MP names given per flow by `name`.
template <class Name>
std::set<std::pair<std::string, std::string>> named_sync_points(const DemoSet& set, Name name) {
  const auto graphs = build_sequence_graphs(set);
  const SyncAnalysis an = find_sync_points(graphs, static_cast<int>(set.demos.size()), SyncConfig{});
  auto text = [&](const TransitionId& id) {
    return set.task.flows[id.flow].name + ": " + (id.is_start() ? std::string("start") : name(id.flow, id.from)) +
           " -> " + name(id.flow, id.to);
  };
  std::set<std::pair<std::string, std::string>> out;
  for (const auto& [a, b] : an.sync_points) out.insert({text(a), text(b)});
  return out;
}

struct SegmenterCheck {
  std::vector<int> mps;  // MPs found per flow
  SegmentationScore score;
  bool same_sync_points = false;
  size_t truth_sync_points = 0;
  std::string report;  // scores and both SP lists, for failure messages
};

// Segments `truth` (its labels ignored) and checks the acceptance bounds: label accuracy >= 98 %
// and median transition timing error <= two samples in every flow.
inline SegmenterCheck check_against_truth(const DemoSet& truth, const SegmenterConfig& config) {
  SegmenterCheck r;
  const Segmentation seg = segment(truth, config);
  const DemoSet found = apply_segmentation(truth, seg);
  r.score = score_segmentation(found, truth, ScoreConfig{});
  const double dt = 1.0 / truth.task.rate_hz;
  std::ostringstream report;
  for (size_t c = 0; c < r.score.flows.size(); ++c) {
    const FlowScore& f = r.score.flows[c];
    r.mps.push_back(static_cast<int>(seg.flows[c].mp_names.size()));
    report << f.flow << ": accuracy " << f.accuracy << ", timing median " << f.timing.median << " s, max "
           << f.timing.max << " s, F1 " << f.f1 << "\n";
    EXPECT_GE(f.accuracy, 0.98) << f.flow;
    EXPECT_LE(f.timing.median, 2.0 * dt + 1e-9) << f.flow;
  }
  const auto truth_sps = named_sync_points(truth, [&](int c, int k) { return truth.mp_names[c][k]; });
  const auto found_sps = named_sync_points(
      found, [&](int c, int k) { return matched_name(truth, r.score.flows[static_cast<size_t>(c)], k); });
  r.truth_sync_points = truth_sps.size();
  r.same_sync_points = truth_sps == found_sps;
  report << "truth SPs:\n";
  for (const auto& [a, b] : truth_sps) report << "  " << a << " <-> " << b << "\n";
  report << "found SPs (names matched):\n";
  for (const auto& [a, b] : found_sps) report << "  " << a << " <-> " << b << "\n";
  r.report = report.str();
  return r;
}

}  // namespace seqsync::test
