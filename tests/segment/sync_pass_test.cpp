// The Segmenter's second pass and its consistency measure on small hand-built sets: two flows
// whose hands rest at goals and move between them, labelled by hand the way a first pass might.
#include "seqsync/segment/sync_pass.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "seqsync/segment/segmenter.hpp"

namespace seqsync {
namespace {

// A piece of one flow: `samples` samples that move linearly (over the first half) from where the
// previous run ended to `goal`, then rest there, labelled `mp`.
struct Piece {
  int samples;
  Eigen::Vector3d goal;
  int mp;
};

// Two flows "a" and "b" (controls a.x..a.z, b.x..b.z), 10 Hz; one demonstration per entry of
// `demos`, each a list of runs per flow (the runs of one flow must have the same total length as
// the other's). Returns the set and the hand labels as a Segmentation.
std::pair<DemoSet, Segmentation> hand_built(const std::vector<std::vector<std::vector<Piece>>>& demos) {
  DemoSet set;
  set.task.name = "hand_built";
  set.task.rate_hz = 10.0;
  set.task.features = {"a.x", "a.y", "a.z", "b.x", "b.y", "b.z"};
  set.task.flows = {{"a", {0, 1, 2}, {}}, {"b", {3, 4, 5}, {}}};
  Segmentation seg;
  seg.flows.resize(2);
  for (size_t m = 0; m < demos.size(); ++m) {
    Demonstration d;
    d.name = "demo_" + std::to_string(m) + ".csv";
    int n = 0;
    for (const Piece& r : demos[m][0]) n += r.samples;
    d.t = Eigen::VectorXd::LinSpaced(n, 0.0, (n - 1) / 10.0);
    d.F = Eigen::MatrixXd::Zero(6, n);
    for (int c = 0; c < 2; ++c) {
      std::vector<int> labels;
      Eigen::Vector3d at = Eigen::Vector3d::Zero();
      int i = 0;
      for (const Piece& r : demos[m][static_cast<size_t>(c)]) {
        const int move = r.samples / 2;
        for (int k = 0; k < r.samples; ++k, ++i) {
          const double s = std::min(1.0, (k + 1.0) / move);
          d.F.block<3, 1>(3 * c, i) = at + s * (r.goal - at);
          labels.push_back(r.mp);
        }
        at = r.goal;
      }
      EXPECT_EQ(i, n) << "flows of demo " << m << " differ in length";
      seg.flows[static_cast<size_t>(c)].flow = set.task.flows[static_cast<size_t>(c)].name;
      seg.flows[static_cast<size_t>(c)].labels.push_back(labels);
    }
    set.demos.push_back(d);
  }
  return {set, seg};
}

const Eigen::Vector3d kA0{0.0, 0.0, 0.0}, kA1{0.3, 0.0, 0.0}, kA2{0.3, 0.3, 0.0}, kA3{0.0, 0.3, 0.3};
const Eigen::Vector3d kB0{1.0, 0.0, 0.0}, kB1{1.0, 0.3, 0.0}, kB2{1.3, 0.3, 0.0}, kB3{1.3, 0.0, 0.3};

// Flow a: 20 samples to A1, 30 to A2, 30 to A3 (its switch into that run at sample 50), 20 back to
// A0; flow b: 30 to B1, 20 to B2, 20 to B3 (into it at sample 50 + b_shift: coincident with a's),
// 30 back to B0. The runs into A3 and B3 have MP ids a3_mp and b3_mp, the others 0, 1 and 3.
std::vector<std::vector<Piece>> demo(int a3_mp, int b3_mp, int b_shift = 0) {
  return {{{20, kA1, 0}, {30, kA2, 1}, {30, kA3, a3_mp}, {20, kA0, 3}},
          {{30, kB1, 0}, {20 + b_shift, kB2, 1}, {20 - b_shift, kB3, b3_mp}, {30, kB0, 3}}};
}

TEST(SyncPass, LabelChangesAndCoincidentSwitches) {
  EXPECT_TRUE(label_changes({}).empty());
  const auto changes = label_changes({4, 4, 1, 1, 1, 4});
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].sample, 2);
  EXPECT_EQ(changes[0].from, 4);
  EXPECT_EQ(changes[0].to, 1);
  EXPECT_EQ(changes[1].sample, 5);

  // b switches at 50 and at 52, a at 50 and 51: matched one to one, nearest first (51-52, 50-50).
  DemoSet set;
  set.task.flows = {{"a", {}, {}}, {"b", {}, {}}};
  Demonstration d;
  d.t = Eigen::VectorXd::LinSpaced(100, 0.0, 9.9);
  set.demos = {d};
  std::vector<int> a(100, 0), b(100, 0);
  std::fill(a.begin() + 50, a.end(), 1);
  std::fill(a.begin() + 51, a.end(), 2);
  std::fill(b.begin() + 50, b.end(), 1);
  std::fill(b.begin() + 52, b.end(), 2);
  const auto found = coincident_switches(set, {{a}, {b}}, 0.25);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].a.sample, 50);
  EXPECT_EQ(found[0].b.sample, 50);
  EXPECT_EQ(found[1].a.sample, 51);
  EXPECT_EQ(found[1].b.sample, 52);
  EXPECT_TRUE(coincident_switches(set, {{a}, {b}}, 0.05).size() == 1u);  // only 50-50
}

TEST(SyncPass, OneMomentGetsOneNameInEveryDemonstration) {
  // The same moment (a into A3 with b into B3, both at sample 50, same end points) is MP 2 of both
  // flows in three demonstrations and MP 4 of flow a in the fourth, MP 5 of flow b in the fifth.
  auto [set, seg] = hand_built({demo(2, 2), demo(2, 2), demo(2, 2), demo(4, 2), demo(2, 5)});
  Segmentation before = seg;
  const SyncPassReport report = sync_pass(set, seg, SyncPassConfig{});
  EXPECT_EQ(report.unified, 2);
  EXPECT_EQ(report.snapped, 0);
  for (size_t m = 1; m < set.demos.size(); ++m)
    for (int c = 0; c < 2; ++c)
      EXPECT_EQ(seg.flows[c].labels[m], seg.flows[c].labels[0]) << "demo " << m << " flow " << c;
  // Only the runs of that moment changed.
  EXPECT_EQ(seg.flows[0].labels[0], before.flows[0].labels[0]);
  EXPECT_EQ(seg.flows[0].labels[3], before.flows[0].labels[0]);

  // The consistency measure before and after: one named pair in all five demonstrations.
  auto labelled = [&](const Segmentation& s) {
    Segmentation named = s;
    for (int c = 0; c < 2; ++c) name_mps_and_learn_goals(set, c, named.flows[c], SegmenterConfig{});
    return apply_segmentation(set, named);
  };
  const Consistency was = measure_consistency(labelled(before), 0.5);
  const Consistency now = measure_consistency(labelled(seg), 0.5);
  EXPECT_EQ(was.flows[0].distinct_sequences, 2);
  EXPECT_EQ(was.best_pair_demos, 3);
  EXPECT_EQ(now.flows[0].distinct_sequences, 1);
  EXPECT_EQ(now.flows[1].distinct_sequences, 1);
  EXPECT_EQ(now.best_pair_demos, 5);
  ASSERT_FALSE(now.pairs.empty());
  EXPECT_EQ(now.pairs[0].from_a, "a_mp1");
  EXPECT_EQ(now.pairs[0].to_a, "a_mp2");
  EXPECT_EQ(now.pairs[0].demos, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(now.pairs[0].max_offset, 0.0);
  EXPECT_EQ(labelled(seg).mp_names[0].size(), 4u);  // MP 4 is gone

  // JSON: the fields docs/segmentation.md lists.
  const nlohmann::json j = nlohmann::json::parse(consistency_to_json(now, set));
  EXPECT_EQ(j["window"], 0.5);
  EXPECT_EQ(j["best_pair_demos"], 5);
  EXPECT_EQ(j["flows"]["a"]["distinct_sequences"], 1);
  EXPECT_EQ(j["flows"]["a"]["sequences"][0], (nlohmann::json{"a_mp0", "a_mp1", "a_mp2", "a_mp3"}));
  EXPECT_EQ(j["coincident_pairs"][0]["b"]["to"], "b_mp2");
  EXPECT_EQ(j["coincident_pairs"][0]["demos"][3], "demo_3.csv");
}

TEST(SyncPass, NearCoincidentBoundariesSnapToOneSample) {
  // b switches 2 samples (0.2 s) after a in every demonstration: with snapping both move to the
  // sample nearest the mean time, 51; without, nothing moves.
  auto [set, seg] = hand_built({demo(2, 2, 2), demo(2, 2, 2), demo(2, 2, 2)});
  const Segmentation before = seg;
  SyncPassConfig config;
  EXPECT_EQ(sync_pass(set, seg, config).snapped, 0);
  EXPECT_EQ(seg.flows[1].labels, before.flows[1].labels);
  config.snap = true;
  const SyncPassReport report = sync_pass(set, seg, config);
  EXPECT_EQ(report.snapped, 3);
  for (size_t m = 0; m < 3; ++m) {
    for (int c = 0; c < 2; ++c) {
      const auto& l = seg.flows[c].labels[m];
      EXPECT_EQ(l[50], 1) << c;
      EXPECT_EQ(l[51], 2) << c;
    }
  }
  // Farther apart than the snap window (0.25 s): left alone.
  auto [far_set, far] = hand_built({demo(2, 2, 4), demo(2, 2, 4)});
  const Segmentation far_before = far;
  EXPECT_EQ(sync_pass(far_set, far, config).snapped, 0);
  EXPECT_EQ(far.flows[1].labels, far_before.flows[1].labels);
}

TEST(SyncPass, NothingToUnifyLeavesTheLabelsAlone) {
  // Consistent names: nothing changes.
  {
    auto [set, seg] = hand_built({demo(2, 2), demo(2, 2), demo(2, 2)});
    const Segmentation before = seg;
    const SyncPassReport report = sync_pass(set, seg, SyncPassConfig{});
    EXPECT_EQ(report.coincident, 3 * 1);
    EXPECT_EQ(report.unified, 0);
    for (int c = 0; c < 2; ++c) EXPECT_EQ(seg.flows[c].labels, before.flows[c].labels);
  }
  // A different moment (other end points) under other names stays what it is.
  {
    std::vector<std::vector<Piece>> other = demo(4, 5);
    other[0][2].goal = kA3 + Eigen::Vector3d(0.4, 0.4, 0.4);
    other[1][2].goal = kB3 + Eigen::Vector3d(-0.4, 0.4, 0.4);
    auto [set, seg] = hand_built({demo(2, 2), demo(2, 2), other});
    const Segmentation before = seg;
    EXPECT_EQ(sync_pass(set, seg, SyncPassConfig{}).unified, 0);
    for (int c = 0; c < 2; ++c) EXPECT_EQ(seg.flows[c].labels, before.flows[c].labels);
  }
  // Off, or one flow only: unchanged.
  {
    auto [set, seg] = hand_built({demo(2, 2), demo(4, 2)});
    const Segmentation before = seg;
    SyncPassConfig off;
    off.enabled = false;
    EXPECT_EQ(sync_pass(set, seg, off).coincident, 0);
    EXPECT_EQ(seg.flows[0].labels, before.flows[0].labels);
    seg.flows.pop_back();
    EXPECT_EQ(sync_pass(set, seg, SyncPassConfig{}).coincident, 0);
    EXPECT_EQ(seg.flows[0].labels, before.flows[0].labels);
  }
}

TEST(SyncPass, ConfigCheck) {
  EXPECT_EQ(check(SyncPassConfig{}), "");
  SyncPassConfig c;
  c.snap_window_s = c.window_s + 0.1;
  EXPECT_NE(check(c), "");
  c = SyncPassConfig{};
  c.min_support = 1.5;
  EXPECT_NE(check(c), "");
  c = SyncPassConfig{};
  c.goal_tolerance = -1.0;
  EXPECT_NE(check(c), "");
}

}  // namespace
}  // namespace seqsync
