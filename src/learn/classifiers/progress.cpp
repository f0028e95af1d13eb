// The progress row: progress prediction (Manschitz et al. 2015, "Probabilistic progress
// prediction and sequencing of concurrent movement primitives"; thesis 2.5). Per successor s of a
// node, a kernel ridge regression (RBF kernel, as the svm row's) predicts the MP's progress
// towards s (0 at the MP's start, 1 at the switch to s) from the standardised state; the flow
// switches to the successor whose predicted progress exceeds its threshold by the most, and stays
// while none reaches its threshold.
//
// Training targets, per sample and successor s: the sample's phase when it progresses towards s,
// 0 when it progresses towards another successor or none (a demonstration ending in the MP), and
// for samples after the switch (no phase) 1 if they are s's, else 0: past the switch the MP is done.
// Each row's threshold is chosen on its training data (the switch accuracy of the row, over a
// grid in [0.5, 1]); the ridge strength (fixed grid) and the kernel width (the svm_gamma_scale
// grid, gamma = scale / p) by seeded cross-validation, like the other rows. No randomness.
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cross_validation.hpp"

namespace seqsync {
namespace {

using namespace classifier_detail;

// Ridge strengths, tried strongest first so that a tie keeps the smoother model; C = 1 / lambda
// is recorded.
constexpr double kLambdas[] = {1.0, 0.1, 0.01};
// The kernel ridge solve is cubic in the number of samples: a node with more kept samples than
// this trains on every k-th of them (time order and class proportions kept), k the smallest step
// that fits.
constexpr int kMaxPoints = 400;
// Threshold grid: 0.5, 0.51, ..., 1.0.
constexpr int kThresholds = 51;
constexpr double threshold_at(int i) { return 0.5 + 0.01 * i; }

// The regression target of sample i for successor label `s`.
double target(const TrainingSet& set, int i, int s) {
  const double phase = set.progress.empty() ? NAN : set.progress[static_cast<std::size_t>(i)];
  if (std::isfinite(phase)) return set.toward[static_cast<std::size_t>(i)] == s ? phase : 0.0;
  return set.y[static_cast<std::size_t>(i)] == s ? 1.0 : 0.0;
}

// The decision rule: the successor whose predicted progress pred[r] exceeds its threshold thr[r]
// by the most (the first on a tie), kStay while none reaches its threshold.
template <class Pred, class Thr>
int pick(const Pred& pred, const Thr& thr, Eigen::Index rows, const std::vector<int>& labels) noexcept {
  int best = -1;
  double margin = 0.0;
  for (Eigen::Index r = 0; r < rows; ++r) {
    const double d = pred[r] - thr[r];
    if (d >= 0.0 && (best < 0 || d > margin)) {
      best = static_cast<int>(r);
      margin = d;
    }
  }
  return best < 0 ? kStay : labels[static_cast<std::size_t>(best + 1)];
}

// exp(-gamma |a - b|^2) over p values, summed in feature order (as the decision computes it).
double rbf(const double* a, const double* b, int p, double gamma) {
  double d2 = 0.0;
  for (int j = 0; j < p; ++j) {
    const double d = a[j] - b[j];
    d2 += d * d;
  }
  return std::exp(-gamma * d2);
}

struct ProgressModel {
  std::vector<int> support;  // the training samples (set indices) the rows are expanded on
  Eigen::MatrixXd alpha;     // R x l
  Eigen::VectorXd b;         // R
  Eigen::VectorXd thr;       // R
};

// Fits the rows on the samples idx given the set's kernel matrix K (m x m): per row r,
// (K_idx + lambda I) alpha_r = t_r - b_r with b_r the mean target, then each row's threshold on
// the same samples.
ProgressModel fit(const TrainingSet& set, const Eigen::MatrixXd& K, const std::vector<int>& idx,
                  const std::vector<int>& labels, double lambda) {
  const int R = static_cast<int>(labels.size()) - 1;
  const auto m = static_cast<Eigen::Index>(idx.size());
  Eigen::MatrixXd Ki(m, m);
  for (Eigen::Index a = 0; a < m; ++a)
    for (Eigen::Index c = 0; c < m; ++c) Ki(a, c) = K(idx[static_cast<size_t>(a)], idx[static_cast<size_t>(c)]);
  Eigen::MatrixXd T(m, R);
  for (Eigen::Index k = 0; k < m; ++k)
    for (int r = 0; r < R; ++r) T(k, r) = target(set, idx[static_cast<size_t>(k)], labels[static_cast<size_t>(r + 1)]);
  ProgressModel model;
  model.support = idx;
  model.b = T.colwise().mean().transpose();
  T.rowwise() -= model.b.transpose();
  Eigen::MatrixXd G = Ki;
  G.diagonal().array() += lambda;
  const Eigen::MatrixXd alpha = G.llt().solve(T);  // m x R
  model.alpha = alpha.transpose();
  model.thr.resize(R);
  Eigen::MatrixXd P = Ki * alpha;  // m x R in-sample predictions
  P.rowwise() += model.b.transpose();
  for (int r = 0; r < R; ++r) {
    const int s = labels[static_cast<size_t>(r + 1)];
    int best_hits = -1;
    std::vector<int> tied;
    for (int t = 0; t < kThresholds; ++t) {
      int hits = 0;
      for (Eigen::Index k = 0; k < m; ++k)
        hits += (P(k, r) >= threshold_at(t)) == (set.y[static_cast<size_t>(idx[static_cast<size_t>(k)])] == s);
      if (hits > best_hits) {
        best_hits = hits;
        tied.assign(1, t);
      } else if (hits == best_hits) {
        tied.push_back(t);
      }
    }
    // Of equally good thresholds the middle one: the widest margin on both sides.
    model.thr[r] = threshold_at(tied[tied.size() / 2]);
  }
  return model;
}

// The rows' predicted progress at sample i of the set.
void predict(const ProgressModel& model, const Eigen::MatrixXd& K, int i, Eigen::VectorXd& out) {
  out = model.b;
  for (size_t k = 0; k < model.support.size(); ++k)
    out += model.alpha.col(static_cast<Eigen::Index>(k)) * K(i, model.support[k]);
}

// Every k-th sample of the set (and its fold), k = ceil(size / kMaxPoints).
void thin(const TrainingSet& in, const std::vector<int>& in_fold, TrainingSet& out, std::vector<int>& out_fold) {
  const int step = (in.size() + kMaxPoints - 1) / kMaxPoints;
  out.p = in.p;
  for (int i = 0; i < in.size(); i += step) {
    out.z.insert(out.z.end(), in.row(i), in.row(i) + in.p);
    out.y.push_back(in.y[static_cast<size_t>(i)]);
    out.progress.push_back(in.progress.empty() ? NAN : in.progress[static_cast<size_t>(i)]);
    out.toward.push_back(in.toward.empty() ? kStay : in.toward[static_cast<size_t>(i)]);
    out_fold.push_back(in_fold[static_cast<size_t>(i)]);
  }
}

void train(const TrainingSet& all, const std::vector<int>& all_fold, const ClassifierConfig& config, std::uint64_t,
           TransitionClassifier& c) {
  TrainingSet thinned;
  std::vector<int> thinned_fold;
  const bool thin_out = all.size() > kMaxPoints;
  if (thin_out) thin(all, all_fold, thinned, thinned_fold);
  const TrainingSet& set = thin_out ? thinned : all;
  const std::vector<int>& fold = thin_out ? thinned_fold : all_fold;
  std::vector<int> labels{kStay};
  for (int label : set.y)
    if (label != kStay) labels.push_back(label);
  std::sort(labels.begin() + 1, labels.end());
  labels.erase(std::unique(labels.begin() + 1, labels.end()), labels.end());

  const int m = set.size();
  const std::vector<double> scales = sorted_copy(config.svm_gamma_scale);
  int best_correct = -1;
  double best_lambda = kLambdas[0];
  double best_gamma = scales.front() / set.p;
  Eigen::MatrixXd K(m, m);
  Eigen::VectorXd pred;
  for (double scale : scales) {
    const double gamma = scale / set.p;
    for (int a = 0; a < m; ++a)
      for (int b = 0; b <= a; ++b) K(a, b) = K(b, a) = rbf(set.row(a), set.row(b), set.p, gamma);
    for (double lambda : kLambdas) {
      const int correct = count_cv_correct(
          set, fold, config.folds, [&](const std::vector<int>& train_idx, const std::vector<int>& test_idx, int) {
            const ProgressModel model = fit(set, K, train_idx, labels, lambda);
            int hits = 0;
            for (int i : test_idx) {
              predict(model, K, i, pred);
              hits += pick(pred, model.thr, model.thr.size(), labels) == set.y[static_cast<size_t>(i)] ? 1 : 0;
            }
            return hits;
          });
      if (correct > best_correct) {
        best_correct = correct;
        best_lambda = lambda;
        best_gamma = gamma;
      }
    }
  }
  for (int a = 0; a < m; ++a)
    for (int b = 0; b <= a; ++b) K(a, b) = K(b, a) = rbf(set.row(a), set.row(b), set.p, best_gamma);
  const ProgressModel model = fit(set, K, all_indices(m), labels, best_lambda);
  c.kind = ClassifierKind::progress;
  c.labels = labels;
  c.C = 1.0 / best_lambda;
  c.gamma = best_gamma;
  c.cv_accuracy = static_cast<double>(best_correct) / m;
  c.sv.resize(m, set.p);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < set.p; ++j) c.sv(i, j) = set.row(i)[j];
  c.sv_coef = model.alpha;
  c.bias_w = model.b;
  c.threshold = model.thr;
}

// ---- decision ----

int num_values(const TransitionClassifier& c) noexcept { return c.num_classes() - 1; }

Eigen::Index work_size(const TransitionClassifier& c) noexcept { return c.sv.rows(); }

// The predicted progress of every successor row: bias_w[r] + sum_i sv_coef(r, i) k(z, sv_i),
// the kernel accumulated feature by feature over all support points at once (sv is column major).
void values(const TransitionClassifier& c, DecisionScratch& s) noexcept {
  const Eigen::Index l = c.sv.rows();
  const Eigen::Index p = c.sv.cols();
  double* const k = s.kernel.data();
  for (Eigen::Index i = 0; i < l; ++i) k[i] = 0.0;
  for (Eigen::Index j = 0; j < p; ++j) {
    const double zj = s.z[j];
    const double* const column = c.sv.col(j).data();
    for (Eigen::Index i = 0; i < l; ++i) {
      const double d = zj - column[i];
      k[i] += d * d;
    }
  }
  for (Eigen::Index i = 0; i < l; ++i) k[i] = std::exp(-c.gamma * k[i]);
  for (Eigen::Index r = 0; r < c.sv_coef.rows(); ++r) {
    double sum = c.bias_w[r];
    for (Eigen::Index i = 0; i < l; ++i) sum += c.sv_coef(r, i) * k[i];
    s.dec[r] = sum;
  }
}

int choose(const TransitionClassifier& c, DecisionScratch& s) noexcept {
  return pick(s.dec, c.threshold, c.threshold.size(), c.labels);
}

// The predicted progress beyond its threshold of the successor closest to switching (>= 0 where
// choose() switches).
double switch_margin(const TransitionClassifier& c, const DecisionScratch& s) noexcept {
  double best = -std::numeric_limits<double>::infinity();
  for (Eigen::Index r = 0; r < c.threshold.size(); ++r) best = std::max(best, s.dec[r] - c.threshold[r]);
  return best;
}

// ---- model file ----

void write(const TransitionClassifier& c, nlohmann::json& j) {
  j["gamma"] = c.gamma;
  j["sv"] = matrix_json(c.sv);
  j["alpha"] = matrix_json(c.sv_coef);
  j["bias"] = vector_json(c.bias_w);
  j["threshold"] = vector_json(c.threshold);
}

void read(const JsonField& j, TransitionClassifier& c) {
  if (c.labels.front() != kStay) j["labels"].fail("a progress classifier's first label must be 0 (stay)");
  const long long p = static_cast<long long>(c.features.size());
  const long long rows = c.num_classes() - 1;
  const JsonField gamma = j["gamma"];
  c.gamma = read_number(gamma);
  if (!(c.gamma > 0.0)) gamma.fail("must be positive");
  const JsonField sv = j["sv"];
  if (!sv.value().is_array()) sv.fail("expected an array");
  const auto l = static_cast<long long>(sv.value().size());
  if (l < 1) sv.fail("needs at least one support point");
  c.sv = read_matrix(sv, l, p);
  c.sv_coef = read_matrix(j["alpha"], rows, l);
  c.bias_w = read_vector(j["bias"], rows);
  c.threshold = read_vector(j["threshold"], rows);
}

}  // namespace

const ClassifierRow& classifier_row_progress() {
  static const ClassifierRow row{ClassifierType::progress,
                                 "progress",
                                 "progress prediction, kernel ridge regression of the MP's phase",
                                 &train,
                                 &num_values,
                                 &work_size,
                                 &values,
                                 &choose,
                                 &switch_margin,
                                 {"gamma", "sv", "alpha", "bias", "threshold"},
                                 &write,
                                 &read};
  return row;
}

}  // namespace seqsync
