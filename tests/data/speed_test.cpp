#include "seqsync/data/speed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

namespace seqsync {
namespace {

// One control sampled at 100 Hz for `duration` s along the path x(t).
struct Path {
  Eigen::VectorXd t;
  Eigen::MatrixXd X;  // 1 x n
};
Path one_control(const std::function<double(double)>& x, double duration) {
  Path p;
  const int n = static_cast<int>(std::lround(duration * 100.0)) + 1;
  p.t.resize(n);
  p.X.resize(1, n);
  for (int i = 0; i < n; ++i) {
    p.t[i] = i * 0.01;
    p.X(0, i) = x(p.t[i]);
  }
  return p;
}
// 0 before t0, 1 after t1, a cosine ramp between (the profile of an attractor-like movement).
double smooth_step(double t, double t0, double t1) {
  if (t <= t0) return 0.0;
  if (t >= t1) return 1.0;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * (t - t0) / (t1 - t0));
}

TEST(SettledPosition, IsWhereTheHandsOwnMovementEnded) {
  auto goal = [](const Path& p) { return settled_position(p.t, p.X)[0]; };
  auto last = [](const Path& p) { return p.X(0, p.X.cols() - 1); };
  // Move 0 -> 1 in 1 s, wait: the end point.
  EXPECT_EQ(goal(one_control([](double t) { return smooth_step(t, 0.0, 1.0); }, 3.0)), 1.0);
  // Move, wait, pushed 4 mm (0.4 % of the move) by someone else at 2 s, wait: where it came to
  // rest before the push.
  const Path pushed =
      one_control([](double t) { return smooth_step(t, 0.0, 1.0) + 0.004 * smooth_step(t, 2.0, 2.3); }, 3.0);
  EXPECT_EQ(goal(pushed), 1.0);
  // Two movements of its own (a pause half way, then the rest of the way): the end point.
  const Path paused =
      one_control([](double t) { return 0.5 * smooth_step(t, 0.0, 0.5) + 0.5 * smooth_step(t, 1.0, 1.5); }, 3.0);
  EXPECT_EQ(goal(paused), 1.0);
  // A last movement of 25 % of the largest is its own: the end point.
  const Path corrected =
      one_control([](double t) { return smooth_step(t, 0.0, 1.0) + 0.25 * smooth_step(t, 2.0, 2.3); }, 3.0);
  EXPECT_DOUBLE_EQ(goal(corrected), 1.25);
  // Still moving at the end (cut mid-way): the last sample.
  const Path cut = one_control([](double t) { return smooth_step(t, 0.0, 1.0); }, 0.6);
  EXPECT_DOUBLE_EQ(goal(cut), last(cut));
  // The push hidden in 1 mm of sensor noise: the last sample, as for noisy recordings in general.
  Path noisy = pushed;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.001);
  for (Eigen::Index i = 0; i < noisy.X.cols(); ++i) noisy.X(0, i) += noise(rng);
  EXPECT_DOUBLE_EQ(goal(noisy), last(noisy));
  // Two or fewer samples: the last.
  EXPECT_EQ(settled_position(pushed.t.head(2), pushed.X.leftCols(2))[0], pushed.X(0, 1));
  // Three controls: the push in one of them is found the same way.
  Path three = pushed;
  three.X.conservativeResize(3, Eigen::NoChange);
  three.X.row(1) = 2.0 * pushed.X.row(0);
  three.X.row(2).setConstant(0.5);
  const Eigen::VectorXd g = settled_position(three.t, three.X);
  EXPECT_EQ(g, Eigen::Vector3d(1.0, 2.0, 0.5));
}

// speed of x(t) = 0.3 t (one control) is 0.3 everywhere, of a constant 0.
TEST(FlowSpeed, SlopeOfALocalLinearFit) {
  const Path ramp = one_control([](double t) { return 0.3 * t; }, 1.0);
  const Eigen::VectorXd s = flow_speed(ramp.t, ramp.X, {0}, 0.04);
  for (Eigen::Index i = 0; i < s.size(); ++i) EXPECT_NEAR(s[i], 0.3, 1e-9) << i;
}

}  // namespace
}  // namespace seqsync
