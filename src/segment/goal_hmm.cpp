// Baum-Welch for the goal HMM: Gaussian end points per MP, per-MP frames, seeded k-means++ starts,
// a covariance floor, and BIC over the number of MPs.
#include "seqsync/segment/goal_hmm.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace seqsync {

std::string check(const GoalHmmConfig& c) {
  if (c.min_mps < 1 || c.min_mps > 100) return "minimum number of MPs must be in [1, 100]";
  if (c.max_mps < c.min_mps || c.max_mps > 100) return "maximum number of MPs must be in [minimum, 100]";
  if (c.restarts < 1 || c.restarts > 1000) return "restarts must be in [1, 1000]";
  if (c.max_iterations < 1 || c.max_iterations > 100000) return "iterations must be in [1, 100000]";
  if (!(c.tolerance >= 0.0 && c.tolerance < 1.0)) return "tolerance must be in [0, 1)";
  if (!(c.covariance_floor > 0.0 && c.covariance_floor <= 1.0)) return "covariance floor must be in (0, 1]";
  if (!(c.frame_margin > 0.0 && c.frame_margin <= 1.0)) return "frame margin must be in (0, 1]";
  return "";
}

void weighted_moments(const Eigen::MatrixXd& points, const Eigen::VectorXd& weights, Eigen::VectorXd& mean,
                      Eigen::MatrixXd& covariance) {
  const Eigen::Index D = points.rows();
  const Eigen::VectorXd w = weights.size() == 0 ? Eigen::VectorXd::Ones(points.cols()) : weights;
  const double total = w.sum();
  if (!(total > 0.0)) {
    mean = Eigen::VectorXd::Zero(D);
    covariance = Eigen::MatrixXd::Zero(D, D);
    return;
  }
  mean = points * w / total;
  const Eigen::MatrixXd centred = points.colwise() - mean;
  covariance = centred * w.asDiagonal() * centred.transpose() / total;
}

int fit_goal(const GoalData& data, const Eigen::VectorXd& weights, double margin, Eigen::VectorXd& mean,
             Eigen::MatrixXd& covariance) {
  std::vector<Eigen::VectorXd> means(data.frames.size());
  std::vector<Eigen::MatrixXd> covs(data.frames.size());
  std::vector<double> spread(data.frames.size());
  for (size_t f = 0; f < data.frames.size(); ++f) {
    weighted_moments(data.points[f], weights, means[f], covs[f]);
    spread[f] = data.frame_rows > 0 ? covs[f].topLeftCorner(data.frame_rows, data.frame_rows).trace() : covs[f].trace();
  }
  const int frame = choose_frame(spread, margin);
  mean = means[static_cast<size_t>(frame)];
  covariance = covs[static_cast<size_t>(frame)];
  return frame;
}

Eigen::MatrixXd goal_log_emission(const GoalHmm& hmm, const GoalData& data, int begin, int end) {
  const auto K = static_cast<Eigen::Index>(hmm.states.size());
  Eigen::MatrixXd out(K, end - begin);
  for (Eigen::Index k = 0; k < K; ++k) {
    const GoalState& s = hmm.states[static_cast<size_t>(k)];
    const Eigen::Index D = s.mean.size();
    const Eigen::LLT<Eigen::MatrixXd> llt(s.covariance);
    const Eigen::MatrixXd L = llt.matrixL();
    const double log_det = 2.0 * L.diagonal().array().log().sum();
    const Eigen::MatrixXd z = llt.matrixL().solve(
        data.points[static_cast<size_t>(s.frame)].middleCols(begin, end - begin).colwise() - s.mean);
    out.row(k) = (-0.5 * (static_cast<double>(D) * std::log(2.0 * std::numbers::pi) + log_det) -
                  0.5 * z.colwise().squaredNorm().array())
                     .matrix();
  }
  return out;
}

namespace {

// Variance added to every covariance: (floor x RMS spread of all world end points)^2.
double floor_variance(const GoalData& data, double floor) {
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
  weighted_moments(data.points[0], Eigen::VectorXd(), mean, cov);
  const double spread = cov.trace();
  const double scale = 1.0 + data.points[0].squaredNorm() / std::max(1, data.num_observations());
  return std::max(floor * floor * spread, 1e-12 * scale);
}

// k-means++ seeding and a few Lloyd steps on the world end points: the starting states.
GoalHmm initial_model(const GoalData& data, int K, double floor_var, std::mt19937_64& rng) {
  const Eigen::MatrixXd& X = data.points[0];
  const Eigen::Index D = X.rows();
  const Eigen::Index N = X.cols();
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Eigen::MatrixXd centres(D, K);
  Eigen::VectorXd d2 = Eigen::VectorXd::Constant(N, std::numeric_limits<double>::infinity());
  for (int k = 0; k < K; ++k) {
    Eigen::Index pick = 0;
    const double total = k == 0 ? 0.0 : d2.sum();
    if (total > 0.0 && std::isfinite(total)) {
      double u = uniform(rng) * total;
      for (pick = 0; pick + 1 < N && u >= d2[pick]; ++pick) u -= d2[pick];
    } else {
      pick = std::min<Eigen::Index>(N - 1, static_cast<Eigen::Index>(uniform(rng) * static_cast<double>(N)));
    }
    centres.col(k) = X.col(pick);
    d2 = d2.cwiseMin((X.colwise() - centres.col(k)).colwise().squaredNorm().transpose());
  }
  std::vector<int> assign(static_cast<size_t>(N), 0);
  for (int iteration = 0; iteration < 10; ++iteration) {
    for (Eigen::Index i = 0; i < N; ++i) {
      Eigen::Index best = 0;
      (centres.colwise() - X.col(i)).colwise().squaredNorm().minCoeff(&best);
      assign[static_cast<size_t>(i)] = static_cast<int>(best);
    }
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(D, K);
    Eigen::VectorXd count = Eigen::VectorXd::Zero(K);
    for (Eigen::Index i = 0; i < N; ++i) {
      sum.col(assign[static_cast<size_t>(i)]) += X.col(i);
      count[assign[static_cast<size_t>(i)]] += 1.0;
    }
    for (int k = 0; k < K; ++k)
      if (count[k] > 0.0) centres.col(k) = sum.col(k) / count[k];
  }
  Eigen::VectorXd all_mean;
  Eigen::MatrixXd all_cov;
  weighted_moments(X, Eigen::VectorXd(), all_mean, all_cov);
  GoalHmm hmm;
  hmm.params.initial = Eigen::VectorXd::Constant(K, 1.0 / K);
  hmm.params.transition = Eigen::MatrixXd::Constant(K, K, 1.0 / K);
  for (int k = 0; k < K; ++k) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(N);
    for (Eigen::Index i = 0; i < N; ++i) w[i] = assign[static_cast<size_t>(i)] == k ? 1.0 : 0.0;
    GoalState s;
    Eigen::VectorXd mean;
    if (w.sum() >= 2.0) {
      weighted_moments(X, w, mean, s.covariance);
    } else {
      s.covariance = all_cov / (static_cast<double>(K) * K);
    }
    s.mean = centres.col(k);
    s.covariance += floor_var * Eigen::MatrixXd::Identity(D, D);
    hmm.states.push_back(s);
  }
  return hmm;
}

int count_parameters(int K, Eigen::Index D) {
  return (K - 1) + K * (K - 1) + K * static_cast<int>(D + D * (D + 1) / 2);
}

// Baum-Welch from `hmm` until the likelihood settles; the M-step also picks each state's frame.
void baum_welch(GoalHmm& hmm, const GoalData& data, double floor_var, const GoalHmmConfig& config) {
  const int N = data.num_observations();
  const auto K = static_cast<Eigen::Index>(hmm.states.size());
  const Eigen::Index D = data.points[0].rows();
  const int M = data.num_sequences();
  Eigen::MatrixXd gamma(K, N), xi(K, K);
  Eigen::VectorXd first(K);
  double previous = -std::numeric_limits<double>::infinity();
  for (int iteration = 0;; ++iteration) {
    // E-step.
    const Eigen::MatrixXd log_b = goal_log_emission(hmm, data, 0, N);
    double ll = 0.0;
    xi.setZero();
    first.setZero();
    for (int m = 0; m < M; ++m) {
      const int b = data.sequence_begin[static_cast<size_t>(m)];
      const int T = data.sequence_begin[static_cast<size_t>(m) + 1] - b;
      if (T == 0) continue;
      const HmmPosterior post = forward_backward(hmm.params, log_b.middleCols(b, T));
      ll += post.log_likelihood;
      gamma.middleCols(b, T) = post.state;
      xi += post.transitions;
      first += post.state.col(0);
    }
    hmm.log_likelihood = ll;
    if (!std::isfinite(ll)) return;
    if (iteration >= config.max_iterations || std::abs(ll - previous) <= config.tolerance * (1.0 + std::abs(ll)))
      return;
    previous = ll;

    // M-step.
    hmm.params.initial = first / first.sum();
    for (Eigen::Index i = 0; i < K; ++i) {
      const double row = xi.row(i).sum();
      if (row > 0.0) hmm.params.transition.row(i) = xi.row(i) / row;
    }
    for (Eigen::Index k = 0; k < K; ++k) {
      const Eigen::VectorXd w = gamma.row(k).transpose();
      if (!(w.sum() > 1e-9)) continue;  // an unused state keeps its last parameters
      GoalState& s = hmm.states[static_cast<size_t>(k)];
      s.frame = fit_goal(data, w, config.frame_margin, s.mean, s.covariance);
      s.covariance += floor_var * Eigen::MatrixXd::Identity(D, D);
    }
  }
}

}  // namespace

GoalHmm fit_goal_hmm(const GoalData& data, int K, const GoalHmmConfig& config) {
  const int N = data.num_observations();
  const double floor_var = floor_variance(data, config.covariance_floor);
  GoalHmm best;
  best.log_likelihood = -std::numeric_limits<double>::infinity();
  for (int r = 0; r < config.restarts; ++r) {
    // One stream per (seed, K, start): results do not depend on which other K were tried.
    std::seed_seq seq{static_cast<std::uint32_t>(config.seed), static_cast<std::uint32_t>(config.seed >> 32),
                      static_cast<std::uint32_t>(K), static_cast<std::uint32_t>(r)};
    std::mt19937_64 rng(seq);
    GoalHmm hmm = initial_model(data, K, floor_var, rng);
    baum_welch(hmm, data, floor_var, config);
    if (r == 0 || hmm.log_likelihood > best.log_likelihood) best = std::move(hmm);
  }
  best.parameters = count_parameters(K, data.points[0].rows());
  best.bic = -2.0 * best.log_likelihood + best.parameters * std::log(static_cast<double>(N));
  return best;
}

GoalHmm select_goal_hmm(const GoalData& data, const GoalHmmConfig& config, std::vector<double>* bic_by_k) {
  const int N = data.num_observations();
  const int lo = std::min(config.min_mps, N);
  const int hi = std::min(config.max_mps, N);
  if (bic_by_k != nullptr) bic_by_k->clear();
  GoalHmm best;
  for (int K = lo; K <= hi; ++K) {
    GoalHmm hmm = fit_goal_hmm(data, K, config);
    if (bic_by_k != nullptr) bic_by_k->push_back(hmm.bic);
    if (K == lo || hmm.bic < best.bic) best = std::move(hmm);
  }
  return best;
}

std::vector<int> decode_goal_hmm(const GoalHmm& hmm, const GoalData& data) {
  const int N = data.num_observations();
  std::vector<int> states(static_cast<size_t>(N), 0);
  const Eigen::MatrixXd log_b = goal_log_emission(hmm, data, 0, N);
  for (int m = 0; m < data.num_sequences(); ++m) {
    const int b = data.sequence_begin[static_cast<size_t>(m)];
    const int T = data.sequence_begin[static_cast<size_t>(m) + 1] - b;
    const std::vector<int> path = viterbi(hmm.params, log_b.middleCols(b, T));
    for (int t = 0; t < T; ++t) states[static_cast<size_t>(b + t)] = path[static_cast<size_t>(t)];
  }
  return states;
}

}  // namespace seqsync
