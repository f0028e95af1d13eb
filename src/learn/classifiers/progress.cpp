// The progress row: progress prediction (Manschitz et al. 2015, "Probabilistic progress
// prediction and sequencing of concurrent movement primitives"; thesis 2.5). Per successor s of a
// node, a ridge regression predicts the MP's progress towards s (0 at the MP's start, 1 at the
// switch to s) from the standardised state; the flow switches to the successor whose predicted
// progress exceeds its threshold by the most, and stays while none reaches its threshold.
//
// Training targets, per sample and successor s: the sample's phase when it progresses towards s,
// 0 when it progresses towards another successor or none (a demonstration ending in the MP), and
// for samples after the switch (no phase) 1 if they are s's, else 0: past the switch the MP is done.
// The thresholds are chosen on the training data (the switch accuracy of s's row, over a grid in
// [0.5, 1]); the ridge strength by seeded cross-validation over a fixed grid, like the other rows.
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <vector>

#include "cross_validation.hpp"

namespace seqsync {
namespace {

using namespace classifier_detail;

// Ridge strengths, relative to the number of samples (lambda * m on the normal equations), tried
// strongest first so that a tie keeps the smoother model. C = 1 / lambda is recorded.
constexpr double kLambdas[] = {1e-1, 1e-2, 1e-3, 1e-4};
// Threshold grid: 0.5, 0.51, ..., 1.0.
constexpr int kThresholds = 51;
constexpr double threshold_at(int i) { return 0.5 + 0.01 * i; }

// The regression target of sample i for successor label `s`.
double target(const TrainingSet& set, int i, int s) {
  const double phase = set.progress.empty() ? NAN : set.progress[static_cast<std::size_t>(i)];
  if (std::isfinite(phase)) return set.toward[static_cast<std::size_t>(i)] == s ? phase : 0.0;
  return set.y[static_cast<std::size_t>(i)] == s ? 1.0 : 0.0;
}

struct ProgressModel {
  Eigen::MatrixXd w;    // R x p
  Eigen::VectorXd b;    // R
  Eigen::VectorXd thr;  // R
};

// Predicted progress of every row at sample i of the set.
void predict_rows(const ProgressModel& m, const TrainingSet& set, int i, Eigen::VectorXd& out) {
  const Eigen::Map<const Eigen::VectorXd> z(set.row(i), set.p);
  out = m.w * z + m.b;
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

// Fits the rows on the samples idx: ridge regression on [z, 1] (bias unpenalised), then each
// row's threshold on the same samples.
ProgressModel fit(const TrainingSet& set, const std::vector<int>& idx, const std::vector<int>& labels, double lambda) {
  const int p = set.p;
  const int R = static_cast<int>(labels.size()) - 1;
  const auto m = static_cast<Eigen::Index>(idx.size());
  Eigen::MatrixXd A(m, p + 1);
  Eigen::MatrixXd T(m, R);
  for (Eigen::Index k = 0; k < m; ++k) {
    const int i = idx[static_cast<std::size_t>(k)];
    for (int j = 0; j < p; ++j) A(k, j) = set.row(i)[j];
    A(k, p) = 1.0;
    for (int r = 0; r < R; ++r) T(k, r) = target(set, i, labels[static_cast<std::size_t>(r + 1)]);
  }
  Eigen::MatrixXd G = A.transpose() * A;
  G.diagonal().head(p).array() += lambda * static_cast<double>(m);
  const Eigen::MatrixXd theta = G.ldlt().solve(A.transpose() * T);  // (p + 1) x R
  ProgressModel model;
  model.w = theta.topRows(p).transpose();
  model.b = theta.row(p).transpose();
  model.thr.resize(R);
  const Eigen::MatrixXd P = A * theta;  // m x R predictions
  for (int r = 0; r < R; ++r) {
    const int s = labels[static_cast<std::size_t>(r + 1)];
    int best_hits = -1;
    std::vector<int> tied;
    for (int t = 0; t < kThresholds; ++t) {
      int hits = 0;
      for (Eigen::Index k = 0; k < m; ++k)
        hits +=
            (P(k, r) >= threshold_at(t)) == (set.y[static_cast<std::size_t>(idx[static_cast<std::size_t>(k)])] == s);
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

void train(const TrainingSet& set, const std::vector<int>& fold, const ClassifierConfig& config, std::uint64_t,
           TransitionClassifier& c) {
  std::vector<int> labels{kStay};
  for (int label : set.y)
    if (label != kStay) labels.push_back(label);
  std::sort(labels.begin() + 1, labels.end());
  labels.erase(std::unique(labels.begin() + 1, labels.end()), labels.end());

  int best_correct = -1;
  double best_lambda = kLambdas[0];
  Eigen::VectorXd pred;
  for (double lambda : kLambdas) {
    const int correct = count_cv_correct(
        set, fold, config.folds, [&](const std::vector<int>& train_idx, const std::vector<int>& test_idx, int) {
          const ProgressModel m = fit(set, train_idx, labels, lambda);
          int hits = 0;
          for (int i : test_idx) {
            predict_rows(m, set, i, pred);
            hits += pick(pred, m.thr, m.thr.size(), labels) == set.y[static_cast<std::size_t>(i)] ? 1 : 0;
          }
          return hits;
        });
    if (correct > best_correct) {
      best_correct = correct;
      best_lambda = lambda;
    }
  }
  const ProgressModel m = fit(set, all_indices(set.size()), labels, best_lambda);
  c.kind = ClassifierKind::progress;
  c.labels = labels;
  c.C = 1.0 / best_lambda;
  c.gamma = 0.0;
  c.cv_accuracy = static_cast<double>(best_correct) / set.size();
  c.w = m.w;
  c.bias_w = m.b;
  c.threshold = m.thr;
}

// ---- decision ----

int num_values(const TransitionClassifier& c) noexcept { return c.num_classes() - 1; }

Eigen::Index work_size(const TransitionClassifier&) noexcept { return 0; }

// The predicted progress of every successor row: w.row(r) . z + bias_w[r].
void values(const TransitionClassifier& c, DecisionScratch& s) noexcept {
  const Eigen::Index rows = c.w.rows();
  const Eigen::Index p = c.w.cols();
  for (Eigen::Index r = 0; r < rows; ++r) {
    double sum = 0.0;
    for (Eigen::Index j = 0; j < p; ++j) sum += c.w(r, j) * s.z[j];
    s.dec[r] = sum + c.bias_w[r];
  }
}

int choose(const TransitionClassifier& c, DecisionScratch& s) noexcept {
  return pick(s.dec, c.threshold, c.w.rows(), c.labels);
}

// ---- model file ----

void write(const TransitionClassifier& c, nlohmann::json& j) {
  j["w"] = matrix_json(c.w);
  j["bias"] = vector_json(c.bias_w);
  j["threshold"] = vector_json(c.threshold);
}

void read(const JsonField& j, TransitionClassifier& c) {
  if (c.labels.front() != kStay) j["labels"].fail("a progress classifier's first label must be 0 (stay)");
  const long long p = static_cast<long long>(c.features.size());
  const long long rows = c.num_classes() - 1;
  c.w = read_matrix(j["w"], rows, p);
  c.bias_w = read_vector(j["bias"], rows);
  c.threshold = read_vector(j["threshold"], rows);
}

}  // namespace

const ClassifierRow& classifier_row_progress() {
  static const ClassifierRow row{ClassifierType::progress,
                                 "progress",
                                 "progress prediction, ridge regression of the MP's phase",
                                 &train,
                                 &num_values,
                                 &work_size,
                                 &values,
                                 &choose,
                                 {"w", "bias", "threshold"},
                                 &write,
                                 &read};
  return row;
}

}  // namespace seqsync
