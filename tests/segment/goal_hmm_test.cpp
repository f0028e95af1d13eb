// The goal HMM: frame rule, moments, recovery of known MPs (number by BIC, frames, decoding) on
// synthetic segment sequences, seeded and statistically.
#include "seqsync/segment/goal_hmm.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

namespace seqsync {
namespace {

TEST(GoalHmm, FrameRuleFavoursTheWorld) {
  EXPECT_EQ(choose_frame({1.0}, 0.5), 0);
  EXPECT_EQ(choose_frame({1.0, 0.6}, 0.5), 0);       // better, but not by the margin
  EXPECT_EQ(choose_frame({1.0, 0.4, 0.2}, 0.5), 2);  // the best of those beating the margin
  EXPECT_EQ(choose_frame({0.0, 0.0}, 0.5), 0);
}

TEST(GoalHmm, WeightedMoments) {
  Eigen::MatrixXd X(2, 3);
  X << 0, 2, 4,  //
      1, 1, 4;
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
  weighted_moments(X, Eigen::Vector3d(1, 1, 0), mean, cov);
  EXPECT_TRUE(mean.isApprox(Eigen::Vector2d(1, 1)));
  EXPECT_NEAR(cov(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(cov(1, 1), 0.0, 1e-12);
  weighted_moments(X, Eigen::VectorXd(), mean, cov);  // unweighted
  EXPECT_TRUE(mean.isApprox(Eigen::Vector2d(2, 2)));
}

// M sequences walking through `goals` in order (3-D), each end point jittered by `noise`; with
// `object_spread` > 0, every sequence has an object displaced at random and goals[k] for k in
// `relative` are relative to it (frames: world, object).
struct Synthetic {
  GoalData data;
  std::vector<int> truth;  // goal index of each observation
};

Synthetic synthetic(std::mt19937_64& rng, const std::vector<Eigen::Vector3d>& goals, int M, double noise,
                    double object_spread = 0.0, const std::vector<int>& relative = {}) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Synthetic s;
  s.data.frames = {"world", "object"};
  std::vector<Eigen::Vector3d> world, rel;
  s.data.sequence_begin = {0};
  for (int m = 0; m < M; ++m) {
    const Eigen::Vector3d object(object_spread * n01(rng), object_spread * n01(rng), 0.0);
    for (int k = 0; k < static_cast<int>(goals.size()); ++k) {
      const bool is_relative = std::find(relative.begin(), relative.end(), k) != relative.end();
      const Eigen::Vector3d jitter(noise * n01(rng), noise * n01(rng), noise * n01(rng));
      const Eigen::Vector3d end =
          goals[static_cast<size_t>(k)] + (is_relative ? object : Eigen::Vector3d::Zero()) + jitter;
      world.push_back(end);
      rel.push_back(end - object);
      s.truth.push_back(k);
    }
    s.data.sequence_begin.push_back(static_cast<int>(world.size()));
  }
  s.data.points.assign(2, Eigen::MatrixXd(3, static_cast<Eigen::Index>(world.size())));
  for (size_t j = 0; j < world.size(); ++j) {
    s.data.points[0].col(static_cast<Eigen::Index>(j)) = world[j];
    s.data.points[1].col(static_cast<Eigen::Index>(j)) = rel[j];
  }
  return s;
}

// Whether decoded states are the truth up to a renaming.
bool same_partition(const std::vector<int>& a, const std::vector<int>& b) {
  std::map<int, int> ab, ba;
  for (size_t i = 0; i < a.size(); ++i) {
    if (ab.count(a[i]) != 0 && ab[a[i]] != b[i]) return false;
    if (ba.count(b[i]) != 0 && ba[b[i]] != a[i]) return false;
    ab[a[i]] = b[i];
    ba[b[i]] = a[i];
  }
  return true;
}

const std::vector<Eigen::Vector3d> kGoals = {{0.0, 0.0, 0.0}, {0.3, 0.0, 0.1}, {0.3, 0.3, 0.4}, {-0.2, 0.1, 0.3}};

TEST(GoalHmm, RecoversTheMpsByBic) {
  std::mt19937_64 rng(1);
  const Synthetic s = synthetic(rng, kGoals, 8, 0.01);
  GoalHmmConfig config;
  std::vector<double> bic;
  const GoalHmm hmm = select_goal_hmm(s.data, config, &bic);
  EXPECT_EQ(hmm.states.size(), 4u);
  EXPECT_EQ(bic.size(), 10u);
  EXPECT_TRUE(same_partition(decode_goal_hmm(hmm, s.data), s.truth));
  for (const auto& st : hmm.states) EXPECT_EQ(st.frame, 0);  // fixed goals: the world frame
  EXPECT_TRUE(std::isfinite(hmm.log_likelihood));
  EXPECT_DOUBLE_EQ(hmm.bic, -2.0 * hmm.log_likelihood + hmm.parameters * std::log(32.0));
}

TEST(GoalHmm, GoalsThatFollowAnObjectAreFittedInItsFrame) {
  std::mt19937_64 rng(2);
  // Goals 1 and 2 move with an object displaced by about 5 cm per demonstration.
  const Synthetic s = synthetic(rng, kGoals, 10, 0.003, 0.05, {1, 2});
  const GoalHmm hmm = fit_goal_hmm(s.data, 4, GoalHmmConfig{});
  const std::vector<int> state = decode_goal_hmm(hmm, s.data);
  EXPECT_TRUE(same_partition(state, s.truth));
  for (int k = 0; k < 4; ++k) {
    const int st = state[static_cast<size_t>(k)];  // the first sequence visits goal k at observation k
    EXPECT_EQ(hmm.states[static_cast<size_t>(st)].frame, (k == 1 || k == 2) ? 1 : 0) << "goal " << k;
  }
}

TEST(GoalHmm, SameSeedSameModel) {
  std::mt19937_64 rng(3);
  const Synthetic s = synthetic(rng, kGoals, 5, 0.02);
  GoalHmmConfig config;
  config.max_mps = 6;
  const GoalHmm a = select_goal_hmm(s.data, config);
  const GoalHmm b = select_goal_hmm(s.data, config);
  EXPECT_EQ(a.log_likelihood, b.log_likelihood);
  EXPECT_EQ(a.params.transition, b.params.transition);
}

// Statistically: over 30 seeded random problems (2-5 random goals at least 15 cm apart, 4-8
// demonstrations, 1 cm jitter) BIC finds the number of MPs and the decoding is right in at
// least 90 % of the trials.
TEST(GoalHmm, RecoveryRateOverRandomProblems) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  const int trials = 30;
  int ok = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const int K = 2 + trial % 4;
    std::vector<Eigen::Vector3d> goals;
    while (static_cast<int>(goals.size()) < K) {
      const Eigen::Vector3d g(u(rng), u(rng), u(rng));
      bool far = true;
      for (const auto& h : goals) far = far && (g - h).norm() > 0.15;
      if (far) goals.push_back(g);
    }
    const Synthetic s = synthetic(rng, goals, 4 + trial % 5, 0.01);
    GoalHmmConfig config;
    config.seed = static_cast<std::uint64_t>(trial);
    config.max_mps = K + 2;  // BIC must not overshoot; fitting larger K only costs time
    const GoalHmm hmm = select_goal_hmm(s.data, config);
    if (static_cast<int>(hmm.states.size()) == K && same_partition(decode_goal_hmm(hmm, s.data), s.truth)) ++ok;
  }
  EXPECT_GE(ok, trials * 9 / 10) << ok << " of " << trials;
}

TEST(GoalHmm, ConfigIsChecked) {
  GoalHmmConfig c;
  EXPECT_EQ(check(c), "");
  c.max_mps = 0;
  EXPECT_NE(check(c), "");
  c = {};
  c.covariance_floor = 0.0;
  EXPECT_NE(check(c), "");
  c = {};
  c.frame_margin = 1.5;
  EXPECT_NE(check(c), "");
}

}  // namespace
}  // namespace seqsync
