// The sparse-lr row: L1-regularised logistic regression trained with liblinear (L1R_LR), grid
// search over C by seeded cross-validation, evaluated by seqsync's allocation-free copy of
// liblinear's predict_values.
//
// Determinism: liblinear's L1R_LR solver shuffles with the global rand(), so every train() runs
// under one global mutex right after srand(derive_seed(seed, kLinearStream, grid point, fold)).
#include <linear.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "cross_validation.hpp"

namespace seqsync {
namespace {

using namespace classifier_detail;

constexpr double kLinearBias = 1.0;  // value of liblinear's appended bias feature

struct LinearModelDeleter {
  void operator()(model* m) const { free_and_destroy_model(&m); }
};
using LinearModelPtr = std::unique_ptr<model, LinearModelDeleter>;

// liblinear's L1R_LR solver shuffles with the global rand(): one lock for all train() calls.
std::mutex& liblinear_mutex() {
  static std::mutex mutex;
  return mutex;
}

// The kept samples as liblinear rows: p features (indices 1..p), the bias feature (index p+1,
// value kLinearBias) and the -1 terminator, as liblinear expects when problem.bias >= 0.
struct LinearRows {
  std::vector<feature_node> nodes;
  std::vector<feature_node*> rows;

  explicit LinearRows(const TrainingSet& set) {
    const int p = set.p;
    nodes.resize(static_cast<std::size_t>(set.size()) * (p + 2));
    rows.resize(set.size());
    for (int i = 0; i < set.size(); ++i) {
      feature_node* row = nodes.data() + static_cast<std::size_t>(i) * (p + 2);
      for (int j = 0; j < p; ++j) row[j] = feature_node{j + 1, set.row(i)[j]};
      row[p] = feature_node{p + 1, kLinearBias};
      row[p + 1] = feature_node{-1, 0.0};
      rows[i] = row;
    }
  }
};

parameter linear_params(double C, double eps) {
  parameter param{};
  param.solver_type = L1R_LR;
  param.eps = eps;
  param.C = C;
  param.nr_weight = 0;
  param.weight_label = nullptr;
  param.weight = nullptr;
  param.p = 0.1;
  param.init_sol = nullptr;
  return param;
}

// Trains L1-regularised logistic regression on the samples `idx`. train() runs under the global
// lock right after srand(rand_seed), so its rand() sequence depends only on rand_seed even when
// other threads train concurrently.
LinearModelPtr fit_linear(const LinearRows& rows, const std::vector<int>& y, const std::vector<int>& idx, int p,
                          double C, double eps, std::uint64_t rand_seed) {
  std::vector<feature_node*> x;
  std::vector<double> labels;
  x.reserve(idx.size());
  labels.reserve(idx.size());
  for (int i : idx) {
    x.push_back(rows.rows[i]);
    labels.push_back(static_cast<double>(y[i]));
  }
  problem prob{};
  prob.l = static_cast<int>(idx.size());
  prob.n = p + 1;
  prob.y = labels.data();
  prob.x = x.data();
  prob.bias = kLinearBias;
  parameter param = linear_params(C, eps);
  if (const char* error = check_parameter(&prob, &param)) {
    destroy_param(&param);
    throw std::runtime_error(std::string("liblinear rejected the parameters: ") + error);
  }
  LinearModelPtr trained;
  {
    const std::lock_guard<std::mutex> lock(liblinear_mutex());
    std::srand(static_cast<unsigned>(rand_seed >> 32));
    trained.reset(::train(&prob, &param));
  }
  destroy_param(&param);
  if (!trained) throw std::runtime_error("liblinear: train returned no model");
  return trained;
}

// Copies a trained liblinear model: w is stored feature-major, w[j * nr_w + r], with the bias
// feature as j = p; nr_w = 1 for two classes (row 0 votes for label[0]), else nr_class.
void copy_linear_model(const model& m, int p, TransitionClassifier& c) {
  const int nr_class = m.nr_class;
  const int nr_w = nr_class == 2 ? 1 : nr_class;
  c.labels.assign(m.label, m.label + nr_class);
  c.w.resize(nr_w, p);
  c.bias_w.resize(nr_w);
  for (int r = 0; r < nr_w; ++r) {
    for (int j = 0; j < p; ++j) c.w(r, j) = m.w[static_cast<std::size_t>(j) * nr_w + r];
    c.bias_w[r] = m.w[static_cast<std::size_t>(p) * nr_w + r] * kLinearBias;
  }
}

// Grid search over C (ascending; ties keep the smaller C) by cross-validation, then the final
// model. Each train() gets its own srand seed from (seed, grid index, fold index); the final
// model uses fold index `folds`.
void train_sparse_lr(const TrainingSet& set, const std::vector<int>& fold, const ClassifierConfig& config,
                     std::uint64_t seed, TransitionClassifier& c) {
  const LinearRows rows(set);
  const std::vector<double> Cs = sorted_copy(config.lr_C);
  int best_correct = -1;
  std::size_t best = 0;
  for (std::size_t g = 0; g < Cs.size(); ++g) {
    const int correct = count_cv_correct(
        set, fold, config.folds, [&](const std::vector<int>& train_idx, const std::vector<int>& test_idx, int f) {
          const LinearModelPtr trained = fit_linear(rows, set.y, train_idx, set.p, Cs[g], config.eps,
                                                    derive_seed(seed, kLinearStream, g, static_cast<std::uint64_t>(f)));
          int hits = 0;
          for (int i : test_idx) {
            const double predicted = predict(trained.get(), rows.rows[i]);
            hits += static_cast<int>(predicted) == set.y[i] ? 1 : 0;
          }
          return hits;
        });
    if (correct > best_correct) {
      best_correct = correct;
      best = g;
    }
  }
  const LinearModelPtr trained =
      fit_linear(rows, set.y, all_indices(set.size()), set.p, Cs[best], config.eps,
                 derive_seed(seed, kLinearStream, best, static_cast<std::uint64_t>(config.folds)));
  c.kind = ClassifierKind::sparse_lr;
  c.C = Cs[best];
  c.gamma = 0.0;
  c.cv_accuracy = static_cast<double>(best_correct) / set.size();
  copy_linear_model(*trained, set.p, c);
}

// ---- decision ----

// liblinear keeps a single weight row for two classes (not for Crammer-Singer, unused).
int num_values(const TransitionClassifier& c) noexcept { return c.num_classes() == 2 ? 1 : c.num_classes(); }

Eigen::Index work_size(const TransitionClassifier&) noexcept { return 0; }

// liblinear's decision values: w.row(r) . z accumulated feature by feature, then the bias
// feature's term (bias_w already holds weight * bias value).
void values(const TransitionClassifier& c, DecisionScratch& s) noexcept {
  const Eigen::Index nr_w = c.w.rows();
  const Eigen::Index p = c.w.cols();
  for (Eigen::Index r = 0; r < nr_w; ++r) {
    double sum = 0.0;
    for (Eigen::Index j = 0; j < p; ++j) sum += c.w(r, j) * s.z[j];
    sum += c.bias_w[r];
    s.dec[r] = sum;
  }
}

// liblinear's choice: the sign for two classes (dec > 0 -> label[0]), else the first largest.
int choose(const TransitionClassifier& c, DecisionScratch& s) noexcept {
  const int nr_class = c.num_classes();
  if (nr_class == 2) return s.dec[0] > 0 ? c.labels[0] : c.labels[1];
  return c.labels[static_cast<std::size_t>(first_argmax(s.dec, nr_class))];
}

// The logit of switching: with two classes liblinear's value is the log-odds of labels[0], so
// the margin's logistic is liblinear's probability of switching (predict_probability); with more,
// the best successor's value over the stay class's (one-vs-rest rows).
double switch_margin(const TransitionClassifier& c, const DecisionScratch& s) noexcept {
  const int nr_class = c.num_classes();
  if (nr_class == 2) return c.labels[0] == kStay ? -s.dec[0] : s.dec[0];
  int stay = -1;
  for (int r = 0; r < nr_class; ++r)
    if (c.labels[static_cast<std::size_t>(r)] == kStay) stay = r;
  if (stay < 0) return std::numeric_limits<double>::infinity();
  double best = -std::numeric_limits<double>::infinity();
  for (int r = 0; r < nr_class; ++r)
    if (r != stay) best = std::max(best, s.dec[r] - s.dec[stay]);
  return best;
}

// ---- model file ----

void write(const TransitionClassifier& c, nlohmann::json& j) {
  j["w"] = matrix_json(c.w);
  j["bias"] = vector_json(c.bias_w);
}

void read(const JsonField& j, TransitionClassifier& c) {
  const long long p = static_cast<long long>(c.features.size());
  const long long nr_w = num_values(c);
  c.w = read_matrix(j["w"], nr_w, p);
  c.bias_w = read_vector(j["bias"], nr_w);
}

}  // namespace

const ClassifierRow& classifier_row_sparse_lr() {
  static const ClassifierRow row{ClassifierType::sparse_lr,
                                 "sparse-lr",
                                 "L1 logistic regression, liblinear",
                                 &train_sparse_lr,
                                 &num_values,
                                 &work_size,
                                 &values,
                                 &choose,
                                 &switch_margin,
                                 {"w", "bias"},
                                 &write,
                                 &read};
  return row;
}

}  // namespace seqsync
