// Forward-backward in log space (with a scaled fast path) and Viterbi.
#include "seqsync/segment/hmm.hpp"

#include <cmath>
#include <limits>

namespace seqsync {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
}  // namespace

namespace {

// log sum_i exp(x_i + log_w_i) for one column j of the matrix A (w = A(:, j) or A(j, :)): first in
// the scaled fast way (exp(x - max x) weighted by w, valid unless that sum comes out tiny, i.e.
// when the terms that matter were far below max x and underflowed), else exactly with the
// maximum of the actual terms.
class LogSumExp {
 public:
  explicit LogSumExp(Eigen::Index K) : scaled_(K) {}
  // Prepares for many sums over the same x.
  void set(const Eigen::VectorXd& x) {
    x_ = &x;
    max_ = x.maxCoeff();
    if (max_ == kNegInf) return;
    scaled_ = (x.array() - max_).exp().matrix();
  }
  // w: the weights (probabilities, >= 0), log_w: their logarithms.
  template <class W, class LogW>
  double sum(const W& w, const LogW& log_w) const {
    if (max_ == kNegInf) return kNegInf;
    const double s = scaled_.dot(w);
    if (s > 1e-250) return max_ + std::log(s);
    double m = kNegInf;
    for (Eigen::Index i = 0; i < w.size(); ++i) m = std::max(m, (*x_)[i] + log_w[i]);
    if (m == kNegInf) return kNegInf;
    double t = 0.0;
    for (Eigen::Index i = 0; i < w.size(); ++i) t += std::exp((*x_)[i] + log_w[i] - m);
    return m + std::log(t);
  }

 private:
  const Eigen::VectorXd* x_ = nullptr;
  double max_ = kNegInf;
  Eigen::VectorXd scaled_;
};

double log_of(double x) { return x > 0.0 ? std::log(x) : kNegInf; }

}  // namespace

HmmPosterior forward_backward(const HmmParams& hmm, const Eigen::MatrixXd& log_emission) {
  const Eigen::Index K = log_emission.rows();
  const Eigen::Index T = log_emission.cols();
  HmmPosterior out;
  out.state = Eigen::MatrixXd::Zero(K, T);
  out.transitions = Eigen::MatrixXd::Zero(K, K);
  if (T == 0) return out;
  const Eigen::MatrixXd& A = hmm.transition;
  const Eigen::MatrixXd log_A = A.unaryExpr([](double x) { return log_of(x); });

  // Forward and backward in log space: log alpha_t(j) = log b_t(j) + log sum_i alpha_t-1(i) A(i, j),
  // log beta_t(i) = log sum_j A(i, j) b_t+1(j) beta_t+1(j). Probabilities of thousands of steps,
  // and emissions thousands of nats apart, stay representable.
  Eigen::MatrixXd log_alpha(K, T), log_beta(K, T);
  LogSumExp lse(K);
  for (Eigen::Index k = 0; k < K; ++k) log_alpha(k, 0) = log_of(hmm.initial[k]) + log_emission(k, 0);
  Eigen::VectorXd column(K);
  for (Eigen::Index t = 1; t < T; ++t) {
    column = log_alpha.col(t - 1);
    lse.set(column);
    for (Eigen::Index j = 0; j < K; ++j) log_alpha(j, t) = log_emission(j, t) + lse.sum(A.col(j), log_A.col(j));
  }
  column = log_alpha.col(T - 1);
  lse.set(column);
  out.log_likelihood = lse.sum(Eigen::VectorXd::Ones(K), Eigen::VectorXd::Zero(K));
  if (out.log_likelihood == kNegInf) {  // the model cannot produce these observations
    out.state.setConstant(1.0 / static_cast<double>(K));
    return out;
  }
  log_beta.col(T - 1).setZero();
  Eigen::VectorXd v(K);  // log b_t+1(j) + log beta_t+1(j)
  for (Eigen::Index t = T - 2; t >= 0; --t) {
    v = log_emission.col(t + 1) + log_beta.col(t + 1);
    lse.set(v);
    for (Eigen::Index i = 0; i < K; ++i) log_beta(i, t) = lse.sum(A.row(i).transpose(), log_A.row(i).transpose());
  }

  // Posteriors. xi_t(i, j) = alpha_t(i) A(i, j) b_t+1(j) beta_t+1(j) / p(o); rows whose state has
  // a negligible posterior (below e^-700) contribute nothing measurable and are skipped.
  const double L = out.log_likelihood;
  out.state = (log_alpha + log_beta).array().unaryExpr([L](double x) { return std::exp(x - L); }).matrix();
  // Each column sums to 1 up to rounding (which grows with |log p(o)|); make it exact.
  for (Eigen::Index t = 0; t < T; ++t) out.state.col(t) /= out.state.col(t).sum();
  for (Eigen::Index t = 0; t + 1 < T; ++t) {
    v = log_emission.col(t + 1) + log_beta.col(t + 1);
    for (Eigen::Index i = 0; i < K; ++i) {
      if (!(log_alpha(i, t) + log_beta(i, t) - L > -700.0)) continue;
      for (Eigen::Index j = 0; j < K; ++j)
        if (A(i, j) > 0.0) out.transitions(i, j) += std::exp(log_alpha(i, t) + log_A(i, j) + v[j] - L);
    }
  }
  return out;
}

std::vector<int> viterbi(const HmmParams& hmm, const Eigen::MatrixXd& log_emission, double* log_probability) {
  const Eigen::Index K = log_emission.rows();
  const Eigen::Index T = log_emission.cols();
  std::vector<int> path(static_cast<size_t>(T), 0);
  if (T == 0) {
    if (log_probability != nullptr) *log_probability = 0.0;
    return path;
  }
  const Eigen::MatrixXd logA = hmm.transition.unaryExpr([](double x) { return log_of(x); });
  Eigen::VectorXd delta(K), prev(K);
  Eigen::MatrixXi back(K, T);
  for (Eigen::Index k = 0; k < K; ++k) delta[k] = log_of(hmm.initial[k]) + log_emission(k, 0);
  for (Eigen::Index t = 1; t < T; ++t) {
    prev = delta;
    for (Eigen::Index j = 0; j < K; ++j) {
      Eigen::Index best = 0;
      double value = prev[0] + logA(0, j);
      for (Eigen::Index i = 1; i < K; ++i) {
        const double v = prev[i] + logA(i, j);
        if (v > value) {
          value = v;
          best = i;
        }
      }
      delta[j] = value + log_emission(j, t);
      back(j, t) = static_cast<int>(best);
    }
  }
  Eigen::Index last = 0;
  for (Eigen::Index k = 1; k < K; ++k)
    if (delta[k] > delta[last]) last = k;
  if (log_probability != nullptr) *log_probability = delta[last];
  path[static_cast<size_t>(T - 1)] = static_cast<int>(last);
  for (Eigen::Index t = T - 1; t > 0; --t) path[static_cast<size_t>(t - 1)] = back(path[static_cast<size_t>(t)], t);
  return path;
}

}  // namespace seqsync
