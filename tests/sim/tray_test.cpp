// The tray scene (models/tray.json, tray.xml): two palms carry a rimless tray with a loose tennis
// ball on it. The scripted demonstrations succeed; an arm that lifts clearly ahead of the other
// (beyond the tolerance measured in docs/simulation.md) tilts the tray and the ball rolls off.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "seqsync/sim/teacher.hpp"
#include "sim_test_util.hpp"

namespace seqsync::sim {
namespace {

TeacherConfig config(int demos, std::uint64_t seed) {
  TeacherConfig c;
  c.scene = load_scene("tray");
  c.demonstrations = demos;
  c.seed = seed;
  return c;
}

TEST(TrayTeacher, EveryScriptedDemonstrationSucceedsOver10Seeds) {
  const int seeds = test::trials(10, 3);
  int successes = 0;
  for (int s = 1; s <= seeds; ++s) {
    const TeacherRun run = teach(config(1, static_cast<std::uint64_t>(s)));
    const Outcome& o = run.outcomes[0];
    EXPECT_TRUE(o.success()) << "seed " << s << ": " << o.reason << " " << o.detail;
    successes += o.success();
  }
  EXPECT_EQ(successes, seeds);
}

TEST(TrayTeacher, LiftFarAheadRollsTheBallOffInMostTrials) {
  // docs/simulation.md: a Lift lead of 0.2 s (3 cm of height difference) is tolerated, 0.3 s drops
  // the ball in some trials, 0.5 s (7 cm) in every measured trial, whichever arm leads. 5 trials per
  // leading arm at 0.5 s; at least 7 of the 10 must fail (all observed fail), all by the ball.
  const int n = test::trials(5, 2);
  int failures = 0, drops = 0;
  for (int early : {0, 1}) {
    for (int m = 0; m < n; ++m) {
      const Outcome o = run_trial(config(n, 41), m, {"Lift", early, 0.5});
      failures += !o.success();
      drops += o.reason == "object_dropped";
    }
  }
  EXPECT_GE(failures, (7 * 2 * n + 9) / 10);
  EXPECT_EQ(drops, failures);  // every failure is the ball rolling off
  // The same trials in sync succeed.
  for (int m = 0; m < n; ++m) EXPECT_TRUE(run_trial(config(n, 41), m, {}).success()) << "trial " << m;
}

}  // namespace
}  // namespace seqsync::sim
