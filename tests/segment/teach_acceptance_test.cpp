// The acceptance on the MuJoCo teacher's sets (seqsync teach box|simple --demos 10):
// segmented as if unlabelled, scored against the simulator's ground truth, label accuracy >= 98 %,
// median transition timing error <= two samples, and sync-points finds the same synchronisation
// points as on the ground truth. Built only with the simulation stage (SEQSYNC_BUILD_SIM).
#include <gtest/gtest.h>

#include "segment_test_util.hpp"
#include "seqsync/sim/teacher.hpp"

namespace seqsync {
namespace {

// Seeds per scene: two in Release; one under the sanitizers, which make the simulation slow.
#ifdef SEQSYNC_SEGMENT_SANITIZED
const std::vector<std::uint64_t> kSeeds = {1};
#else
const std::vector<std::uint64_t> kSeeds = {1, 2};
#endif

DemoSet taught(const std::string& scene, std::uint64_t seed) {
  sim::TeacherConfig config;
  config.scene = sim::load_scene(scene);
  config.demonstrations = 10;
  config.seed = seed;
  const sim::TeacherRun run = sim::teach(config);
  for (const auto& o : run.outcomes) EXPECT_TRUE(o.success());
  return run.set;
}

TEST(TeachAcceptance, BoxScene) {
  for (std::uint64_t seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const test::SegmenterCheck r = test::check_against_truth(taught("box", seed), SegmenterConfig{});
    EXPECT_EQ(r.mps, (std::vector<int>{5, 4}));
    EXPECT_EQ(r.truth_sync_points, 3u);
    EXPECT_TRUE(r.same_sync_points) << r.report;
  }
}

TEST(TeachAcceptance, SimpleScene) {
  for (std::uint64_t seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const test::SegmenterCheck r = test::check_against_truth(taught("simple", seed), SegmenterConfig{});
    EXPECT_EQ(r.mps, (std::vector<int>{4, 4}));
    EXPECT_TRUE(r.same_sync_points) << r.report;
  }
}

}  // namespace
}  // namespace seqsync
