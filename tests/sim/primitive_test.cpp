#include "seqsync/sim/primitive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace seqsync::sim {
namespace {

TEST(Attractor, MatchesTheCriticallyDampedSolutionWhenSlow) {
  // x(t) = g + (x0 - g)(1 + w t) e^{-w t} when the speed bound is never hit.
  const Eigen::Vector3d x0(0.1, -0.2, 0.3), g(0.12, -0.19, 0.31);
  const double w = 6.0;
  Attractor a;
  a.reset(x0);
  for (int k = 1; k <= 200; ++k) {
    a.advance(g, 0.01, w, 10.0, 0.0005);
    const double t = 0.01 * k;
    const Eigen::Vector3d exact = g + (x0 - g) * (1.0 + w * t) * std::exp(-w * t);
    ASSERT_LT((a.x - exact).norm(), 5e-5) << t;  // first-order integration error
  }
}

TEST(Attractor, ApproachesWithoutOvershootAndBoundedSpeed) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d x0(u(rng), u(rng), u(rng)), g(u(rng), u(rng), u(rng));
    const double vmax = 0.2 + 0.3 * (u(rng) + 1.0);
    Attractor a;
    a.reset(x0);
    double last = (x0 - g).norm();
    for (int k = 0; k < 1500; ++k) {
      a.advance(g, 0.01, 6.0, vmax, 0.002);
      ASSERT_LE(a.v.norm(), vmax + 1e-12);
      const double d = (a.x - g).norm();
      ASSERT_LE(d, last + 1e-12) << "overshoot in trial " << trial;
      last = d;
    }
    EXPECT_TRUE(a.converged(g, 1e-4));
  }
}

TEST(Attractor, ResultDoesNotDependOnTheControlRate) {
  const Eigen::Vector3d x0(0, 0, 0), g(0.5, 0.1, -0.2);
  Attractor fast, slow;
  fast.reset(x0);
  slow.reset(x0);
  for (int k = 0; k < 500; ++k) fast.advance(g, 0.002, 6.0, 0.5, 0.002);
  for (int k = 0; k < 100; ++k) slow.advance(g, 0.01, 6.0, 0.5, 0.002);
  EXPECT_LT((fast.x - slow.x).norm(), 1e-12);
}

TEST(Attractor, ConfigIsChecked) {
  AttractorConfig c;
  EXPECT_EQ(check(c), "");
  c.omega = 0.0;
  EXPECT_NE(check(c), "");
  c = AttractorConfig{};
  c.max_speed = std::nan("");
  EXPECT_NE(check(c), "");
  c = AttractorConfig{};
  c.substep = 0.1;
  EXPECT_NE(check(c), "");
}

}  // namespace
}  // namespace seqsync::sim
