// Cut candidates on small synthetic trajectories whose onsets are known exactly.
#include "seqsync/segment/cut_candidates.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace seqsync {
namespace {

constexpr double kRate = 50.0;

// How a movement's displacement grows: `attractor` starts with a jump of acceleration (constant
// acceleration, then constant deceleration: the scripted teachers' point attractors), `smooth`
// with zero acceleration (a cosine velocity profile, like a human's minimum-jerk movement).
enum class Profile { attractor, smooth };

double progress(Profile p, double s) {
  if (p == Profile::smooth) return s - std::sin(2.0 * M_PI * s) / (2.0 * M_PI);
  return s < 0.5 ? 2.0 * s * s : 1.0 - 2.0 * (1.0 - s) * (1.0 - s);
}

// One axis that rests, then moves by `distance` over `duration` seconds from each onset (seconds).
// Returns a 1 x n position row.
Eigen::MatrixXd trajectory(const std::vector<double>& onsets, double duration, double distance, double length_s,
                           Profile profile = Profile::attractor) {
  const int n = static_cast<int>(length_s * kRate);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(1, n);
  for (int i = 0; i < n; ++i) {
    const double t = i / kRate;
    for (double onset : onsets) X(0, i) += distance * progress(profile, std::clamp((t - onset) / duration, 0.0, 1.0));
  }
  return X;
}

Eigen::VectorXd times(Eigen::Index n) {
  Eigen::VectorXd t(n);
  for (Eigen::Index i = 0; i < n; ++i) t[i] = static_cast<double>(i) / kRate;
  return t;
}

struct Cuts {
  SpeedThresholds th;
  std::vector<int> cuts;
};

Cuts cuts_of(const Eigen::MatrixXd& X, const Eigen::MatrixXd& contacts = Eigen::MatrixXd(0, 0), CutConfig config = {}) {
  const Eigen::VectorXd t = times(X.cols());
  std::vector<Eigen::VectorXd> speeds;
  Cuts out;
  out.th = flow_speeds({t}, {X}, config, speeds);
  const Eigen::MatrixXd C = contacts.size() == 0 ? Eigen::MatrixXd(0, X.cols()) : contacts;
  out.cuts = find_cut_candidates(t, X, speeds[0], C, out.th, config);
  return out;
}

TEST(CutCandidates, SpeedOfALineIsItsSlope) {
  const Eigen::VectorXd t = times(40);
  Eigen::MatrixXd F(2, 40);
  for (int i = 0; i < 40; ++i) F.col(i) << 3.0 * t[i], -4.0 * t[i];
  const Eigen::VectorXd s = flow_speed(t, F, {0, 1}, 0.05);
  EXPECT_LT((s.array() - 5.0).abs().maxCoeff(), 1e-9);
  EXPECT_LT(flow_speed(t, Eigen::MatrixXd::Ones(1, 40), {0}, 0.05).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(CutCandidates, OnsetAfterARestIsTheCut) {
  // Movements start at 1.0 s and 3.0 s (samples 50 and 150): only the second is a cut, the rest
  // before the first belongs to the first segment. The sample at 150 has not moved yet, 151 has.
  const Cuts c = cuts_of(trajectory({1.0, 3.0}, 0.8, 0.3, 5.0));
  ASSERT_EQ(c.cuts.size(), 1u);
  EXPECT_NEAR(c.cuts[0], 151, 1);
  EXPECT_GT(c.th.scale, 0.0);
  EXPECT_DOUBLE_EQ(c.th.position_noise, 0.0);
  // A movement that starts with zero acceleration shows only once it has moved measurably: a few
  // samples later, never earlier.
  const Cuts smooth = cuts_of(trajectory({1.0, 3.0}, 0.8, 0.3, 5.0, Profile::smooth));
  ASSERT_EQ(smooth.cuts.size(), 1u);
  EXPECT_GE(smooth.cuts[0], 150);
  EXPECT_LE(smooth.cuts[0], 154);
}

TEST(CutCandidates, ASpeedDipInsideAMovementIsACut) {
  // The second movement starts while the first is still decelerating (at 80 % of its duration):
  // no rest, only a dip of the speed.
  const Eigen::MatrixXd X = trajectory({1.0, 1.64}, 0.8, 0.3, 4.0, Profile::smooth);
  const Cuts c = cuts_of(X);
  ASSERT_EQ(c.cuts.size(), 1u);
  // The speed's minimum: where the decelerating and the accelerating profiles cross (1.72 s).
  EXPECT_NEAR(c.cuts[0] / kRate, 1.72, 0.05);
  // A barely noticeable dip is not a cut.
  const Cuts smooth = cuts_of(trajectory({1.0, 1.4}, 0.8, 0.3, 4.0, Profile::smooth));
  EXPECT_TRUE(smooth.cuts.empty());
}

TEST(CutCandidates, SensorNoiseIsNotMotion) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.001);
  Eigen::MatrixXd X = trajectory({1.0, 3.0, 5.0}, 0.8, 0.3, 7.0);
  Eigen::MatrixXd X3(3, X.cols());
  for (Eigen::Index i = 0; i < X.cols(); ++i) X3.col(i) << X(0, i) + noise(rng), 0.2 + noise(rng), noise(rng);
  const Cuts c = cuts_of(X3);
  EXPECT_NEAR(c.th.position_noise, 0.001, 0.0002);
  ASSERT_EQ(c.cuts.size(), 2u);
  EXPECT_NEAR(c.cuts[0], 151, 2);
  EXPECT_NEAR(c.cuts[1], 251, 2);
  // A flow that never moves has no cuts.
  Eigen::MatrixXd still(3, 300);
  for (Eigen::Index i = 0; i < still.cols(); ++i) still.col(i) << noise(rng), noise(rng), noise(rng);
  EXPECT_TRUE(cuts_of(still).cuts.empty());
}

TEST(CutCandidates, HeavyNoiseWidensTheWindow) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0.0, 0.006);
  Eigen::MatrixXd X = trajectory({1.0, 3.0}, 0.8, 0.3, 5.0);
  for (Eigen::Index i = 0; i < X.cols(); ++i) X(0, i) += noise(rng);
  const Cuts c = cuts_of(X);
  EXPECT_GT(c.th.smoothing_s, CutConfig{}.smoothing_s);
  ASSERT_EQ(c.cuts.size(), 1u);
  EXPECT_NEAR(c.cuts[0], 151, 5);
}

TEST(CutCandidates, ContactChanges) {
  const Eigen::MatrixXd X = trajectory({1.0, 3.0}, 1.0, 0.3, 5.0);
  Eigen::MatrixXd contact = Eigen::MatrixXd::Zero(1, X.cols());
  // Contact at 4.5 s, while resting after the last movement: no cut.
  contact.rightCols(X.cols() - 225).setOnes();
  EXPECT_EQ(cuts_of(X, contact).cuts, (std::vector<int>{151}));
  // Contact in the middle of the first movement (1.5 s), which carries on straight through it:
  // an effect of the movement, no cut.
  contact.setZero();
  contact.rightCols(X.cols() - 75).setOnes();
  EXPECT_EQ(cuts_of(X, contact).cuts, (std::vector<int>{151}));
  // Contact 0.1 s after the second onset: the motion cut stands for both.
  contact.setZero();
  contact.rightCols(X.cols() - 155).setOnes();
  EXPECT_EQ(cuts_of(X, contact).cuts, (std::vector<int>{151}));

  // A movement that turns at constant speed where the contact changes (along x until 1.5 s, then
  // along y): no speed valley, but the contact change is a cut.
  Eigen::MatrixXd turn = Eigen::MatrixXd::Zero(2, 150);
  for (int i = 0; i < 150; ++i) {
    const double t = i / kRate;
    turn(0, i) = 0.3 * std::clamp(t - 1.0, 0.0, 0.5);
    turn(1, i) = 0.3 * std::clamp(t - 1.5, 0.0, 0.5);
  }
  Eigen::MatrixXd touch = Eigen::MatrixXd::Zero(1, 150);
  touch.rightCols(150 - 75).setOnes();
  EXPECT_TRUE(cuts_of(turn).cuts.empty());
  EXPECT_EQ(cuts_of(turn, touch).cuts, (std::vector<int>{75}));
}

TEST(CutCandidates, ConfigIsChecked) {
  CutConfig c;
  EXPECT_EQ(check(c), "");
  c.peak_fraction = c.rest_fraction / 2;
  EXPECT_NE(check(c), "");
  c = {};
  c.max_smoothing_s = c.smoothing_s / 2;
  EXPECT_NE(check(c), "");
  c = {};
  c.speed_quantile = 0.0;
  EXPECT_NE(check(c), "");
}

}  // namespace
}  // namespace seqsync
