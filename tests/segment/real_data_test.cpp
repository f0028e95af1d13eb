// The Segmenter on real recordings beside the repository (../shared/data, never copied in):
// human pick-and-place motion capture with manual segmentations (vMCI), whose boundary F1 has a
// floor here so it cannot silently get worse, and two Franka arms (simple-bimanual-syncro), which
// must segment and yield a synchronisation analysis. Measured values: docs/segmentation.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>

#include "segment_test_util.hpp"
#include "seqsync/segment/qualisys.hpp"

namespace seqsync {
namespace {

namespace fs = std::filesystem;
const std::string kVmci = SEQSYNC_SOURCE_DIR "/../shared/data/vmci-pick-and-place";
const std::string kBimanual = SEQSYNC_SOURCE_DIR "/../shared/data/simple-bimanual-syncro";

// The hand flow as docs/segmentation.md imports it: the mean of the three hand markers.
DemoSet import_vmci(const std::string& prefix) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kVmci)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tsv") == 0 && name.rfind(prefix, 0) == 0)
      files.push_back(e.path());
  }
  QualisysImportConfig config;
  config.flows = {{"hand", {"Hand top", "Hand left", "Hand right"}}};
  config.segmentation = true;
  config.fill_gaps = true;  // the finger markers have occlusions ("nan")
  return import_qualisys(files, config);
}

// Boundary scores at 0.25 s against the human segmentation as imported (first) and with its rests
// joined to the movement before them (second).
std::pair<FlowScore, FlowScore> vmci_scores(const std::string& prefix) {
  const DemoSet reference = import_vmci(prefix);
  const DemoSet found = apply_segmentation(reference, segment(reference, SegmenterConfig{}));
  ScoreConfig config;
  config.tolerance = 0.25;
  const FlowScore plain = score_segmentation(found, reference, config).flows.at(0);
  config.rest_label = "rest";
  return {plain, score_segmentation(found, reference, config).flows.at(0)};
}

TEST(RealData, VmciBoundaryF1HasAFloor) {
  if (!test::real_data_available(kVmci)) GTEST_SKIP() << kVmci << " not found";
  // Floors a little under the values measured with the default configuration, tolerance 0.25 s
  // (docs/segmentation.md): boundary F1 against the human segmentation as imported, and against it
  // with its rests joined to the movement before them (the label rule seqsync segments by).
  struct Floor {
    std::string prefix;
    double f1, f1_rest_joined;
  };
  const std::vector<Floor> floors = {
      {"subject1_", 0.62, 0.82}, {"subject2_", 0.79, 0.90}, {"subject3_", 0.76, 0.95}, {"subject", 0.71, 0.88}};
  for (const auto& floor : floors) {
    const auto [f, g] = vmci_scores(floor.prefix);
    EXPECT_GE(f.f1, floor.f1) << floor.prefix << ": precision " << f.precision << ", recall " << f.recall;
    EXPECT_GE(g.f1, floor.f1_rest_joined) << floor.prefix << ": precision " << g.precision << ", recall " << g.recall;
  }
}

TEST(RealData, BimanualRecordingsSegmentAndYieldSyncAnalysis) {
  if (!test::real_data_available(kBimanual)) GTEST_SKIP() << kBimanual << " not found";
  const DemoSet set = load_demo_set(kBimanual);
  const Segmentation seg = segment(set, SegmenterConfig{});
  const DemoSet found = apply_segmentation(set, seg);
  ASSERT_EQ(seg.flows.size(), 2u);
  for (const auto& f : seg.flows) {
    EXPECT_GE(f.mp_names.size(), 4u) << f.flow;
    EXPECT_LE(f.mp_names.size(), 10u) << f.flow;
  }
  // In execution_01 the right arm, in execution_02 the left arm never moves: one MP there.
  auto mps_in = [&](int flow, int demo) {
    const auto& l = seg.flows[static_cast<size_t>(flow)].labels[static_cast<size_t>(demo)];
    return std::set<int>(l.begin(), l.end()).size();
  };
  EXPECT_EQ(mps_in(0, 0), 1u);
  EXPECT_EQ(mps_in(1, 1), 1u);
  EXPECT_GE(mps_in(0, 2), 5u);
  const auto graphs = build_sequence_graphs(found);
  const SyncAnalysis an = find_sync_points(graphs, static_cast<int>(found.demos.size()), SyncConfig{});
  EXPECT_EQ(an.demonstrations, 8);
  // With partial support (the default 0.5) the arms' joint switch is found although one arm rests
  // in two runs and two runs are a shorter variant: at least one SP whose matched switches are
  // real label changes of the segmented set (checked here against the labels themselves), the two
  // within 0.5 s of each other, in at least 4 executions.
  ASSERT_FALSE(an.sync_points.empty());
  bool found_one = false;
  for (const auto& [a, b] : an.sync_points) {
    const TransitionPair* p = an.find(a, b);
    ASSERT_NE(p, nullptr);
    std::set<int> executions;
    for (const MatchedSwitch& o : p->occurrences) {
      const Demonstration& d = found.demos[static_cast<size_t>(o.demo)];
      const auto changes_at = [&](const TransitionId& id, int sample, double t) {
        const auto& l = d.labels[static_cast<size_t>(id.flow)];
        return sample > 0 && l[sample - 1] == id.from && l[sample] == id.to && d.t[sample] == t;
      };
      EXPECT_TRUE(changes_at(a, o.a_sample, o.a)) << d.name;
      EXPECT_TRUE(changes_at(b, o.b_sample, o.b)) << d.name;
      if (std::abs(o.a - o.b) <= 0.5) executions.insert(o.demo);
    }
    found_one = found_one || executions.size() >= 4;
  }
  EXPECT_TRUE(found_one);
}

// One physical moment, one pair of names: some label change of the right arm and one of the left
// arm, with the same (from, to) names in every execution, happen within 0.5 s of each other in at
// least 4 of the 8 executions (counted here by brute force over all pairs of label changes, not
// with the Segmenter's own coincident_switches, which the consistency measure uses).
TEST(RealData, BimanualRecordingsShowOneNamedCoincidentSwitch) {
  if (!test::real_data_available(kBimanual)) GTEST_SKIP() << kBimanual << " not found";
  const DemoSet set = load_demo_set(kBimanual);
  const DemoSet found = apply_segmentation(set, segment(set, SegmenterConfig{}));
  std::map<std::tuple<int, int, int, int>, std::set<size_t>> demos_of;  // (right from, to, left from, to)
  for (size_t m = 0; m < found.demos.size(); ++m) {
    const Demonstration& d = found.demos[m];
    for (const LabelChange& r : label_changes(d.labels[0]))
      for (const LabelChange& l : label_changes(d.labels[1]))
        if (std::abs(d.t[r.sample] - d.t[l.sample]) <= 0.5) demos_of[{r.from, r.to, l.from, l.to}].insert(m);
  }
  size_t best = 0;
  for (const auto& entry : demos_of) best = std::max(best, entry.second.size());
  EXPECT_GE(best, 4u);
  EXPECT_EQ(measure_consistency(found, 0.5).best_pair_demos, static_cast<int>(best));
}

}  // namespace
}  // namespace seqsync
