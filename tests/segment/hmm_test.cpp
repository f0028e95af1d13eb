// Forward-backward and Viterbi cross-checked against brute force over all K^T state paths on tiny
// random models, and against an independent log-space forward pass on long sequences.
#include "seqsync/segment/hmm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace seqsync {
namespace {

// A random HMM: row-stochastic transitions (some entries zero), emissions spread over `spread` nats.
struct Case {
  HmmParams hmm;
  Eigen::MatrixXd log_b;  // K x T
};

Case random_case(std::mt19937_64& rng, int K, int T, double spread, bool zeros) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Case c;
  c.hmm.initial = Eigen::VectorXd(K);
  c.hmm.transition = Eigen::MatrixXd(K, K);
  for (int k = 0; k < K; ++k) c.hmm.initial[k] = u(rng) + 0.05;
  c.hmm.initial /= c.hmm.initial.sum();
  for (int i = 0; i < K; ++i) {
    for (int j = 0; j < K; ++j) c.hmm.transition(i, j) = zeros && i != j && u(rng) < 0.3 ? 0.0 : u(rng) + 0.01;
    c.hmm.transition.row(i) /= c.hmm.transition.row(i).sum();
  }
  c.log_b = Eigen::MatrixXd(K, T);
  for (int k = 0; k < K; ++k)
    for (int t = 0; t < T; ++t) c.log_b(k, t) = -spread * u(rng);
  return c;
}

double log_of(double x) { return x > 0.0 ? std::log(x) : -std::numeric_limits<double>::infinity(); }

// log p(path, observations).
double path_log_probability(const Case& c, const std::vector<int>& path) {
  double lp = log_of(c.hmm.initial[path[0]]) + c.log_b(path[0], 0);
  for (size_t t = 1; t < path.size(); ++t)
    lp += log_of(c.hmm.transition(path[t - 1], path[t])) + c.log_b(path[t], static_cast<Eigen::Index>(t));
  return lp;
}

// Calls f(path) for every one of the K^T state paths.
template <class F>
void for_each_path(int K, int T, F f) {
  std::vector<int> path(static_cast<size_t>(T), 0);
  while (true) {
    f(path);
    int t = 0;
    while (t < T && ++path[static_cast<size_t>(t)] == K) path[static_cast<size_t>(t++)] = 0;
    if (t == T) return;
  }
}

TEST(Hmm, ForwardBackwardMatchesDirectSummation) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    const int K = 1 + trial % 3;
    const int T = 1 + trial % 6;
    const Case c = random_case(rng, K, T, 5.0, trial % 2 == 0);
    // Direct summation: p(o) and the posteriors over all K^T paths.
    double total = 0.0;
    Eigen::MatrixXd marginal = Eigen::MatrixXd::Zero(K, T), pairs = Eigen::MatrixXd::Zero(K, K);
    for_each_path(K, T, [&](const std::vector<int>& path) {
      const double p = std::exp(path_log_probability(c, path));
      total += p;
      for (int t = 0; t < T; ++t) marginal(path[static_cast<size_t>(t)], t) += p;
      for (int t = 0; t + 1 < T; ++t) pairs(path[static_cast<size_t>(t)], path[static_cast<size_t>(t) + 1]) += p;
    });
    const HmmPosterior post = forward_backward(c.hmm, c.log_b);
    EXPECT_NEAR(post.log_likelihood, std::log(total), 1e-10) << "trial " << trial;
    EXPECT_LT((post.state - marginal / total).cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
    EXPECT_LT((post.transitions - pairs / total).cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
  }
}

TEST(Hmm, ViterbiFindsTheBestPathOfBruteForce) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 80; ++trial) {
    const int K = 2 + trial % 3;
    const int T = 1 + trial % 6;
    const Case c = random_case(rng, K, T, 8.0, trial % 3 == 0);
    double best = -std::numeric_limits<double>::infinity();
    std::vector<int> best_path;
    for_each_path(K, T, [&](const std::vector<int>& path) {
      const double lp = path_log_probability(c, path);
      if (lp > best) {
        best = lp;
        best_path = path;
      }
    });
    double lp = 0.0;
    const std::vector<int> path = viterbi(c.hmm, c.log_b, &lp);
    EXPECT_NEAR(lp, best, 1e-10) << "trial " << trial;
    EXPECT_NEAR(path_log_probability(c, path), best, 1e-10) << "trial " << trial;
    EXPECT_EQ(path, best_path) << "trial " << trial;  // random reals: no ties
  }
}

// An independent reference for long sequences: the forward pass in log space (log-sum-exp).
double log_space_forward(const Case& c) {
  const Eigen::Index K = c.log_b.rows();
  Eigen::VectorXd la(K), next(K);
  for (Eigen::Index k = 0; k < K; ++k) la[k] = log_of(c.hmm.initial[k]) + c.log_b(k, 0);
  for (Eigen::Index t = 1; t < c.log_b.cols(); ++t) {
    for (Eigen::Index j = 0; j < K; ++j) {
      double m = -std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < K; ++i) m = std::max(m, la[i] + log_of(c.hmm.transition(i, j)));
      double s = 0.0;
      for (Eigen::Index i = 0; i < K; ++i) s += std::exp(la[i] + log_of(c.hmm.transition(i, j)) - m);
      next[j] = m + std::log(s) + c.log_b(j, t);
    }
    la = next;
  }
  const double m = la.maxCoeff();
  return m + std::log((la.array() - m).exp().sum());
}

TEST(Hmm, LongSequencesDoNotUnderflow) {
  std::mt19937_64 rng(3);
  // 20000 steps with emissions thousands of nats apart: plain probabilities underflow after a
  // few steps, and exp(log b) of the unlikely states is 0 in double precision.
  const Case c = random_case(rng, 4, 20000, 3000.0, true);
  const HmmPosterior post = forward_backward(c.hmm, c.log_b);
  ASSERT_TRUE(std::isfinite(post.log_likelihood));
  const double reference = log_space_forward(c);
  EXPECT_NEAR(post.log_likelihood, reference, 1e-9 * std::abs(reference));
  EXPECT_TRUE(post.state.allFinite());
  EXPECT_LT((post.state.colwise().sum().array() - 1.0).abs().maxCoeff(), 1e-12);
  // |log p(o)| is about 1.7e7 here: double precision leaves about 1e-7 of relative error per step.
  EXPECT_NEAR(post.transitions.sum(), 19999.0, 0.01);
  double lp = 0.0;
  const std::vector<int> path = viterbi(c.hmm, c.log_b, &lp);
  EXPECT_TRUE(std::isfinite(lp));
  EXPECT_LE(lp, post.log_likelihood);
}

TEST(Hmm, ImpossibleObservationsAndEmptySequences) {
  HmmParams hmm;
  hmm.initial = Eigen::Vector2d(1.0, 0.0);
  hmm.transition = Eigen::Matrix2d::Identity();  // stays in state 0 forever
  Eigen::MatrixXd log_b(2, 3);
  constexpr double kNegInf = -std::numeric_limits<double>::infinity();
  log_b << 0.0, kNegInf, 0.0,  // state 0 cannot emit o_2
      0.0, 0.0, 0.0;
  EXPECT_EQ(forward_backward(hmm, log_b).log_likelihood, kNegInf);
  const HmmPosterior empty = forward_backward(hmm, Eigen::MatrixXd(2, 0));
  EXPECT_EQ(empty.log_likelihood, 0.0);
  EXPECT_EQ(empty.state.cols(), 0);
  EXPECT_TRUE(viterbi(hmm, Eigen::MatrixXd(2, 0)).empty());
}

}  // namespace
}  // namespace seqsync
