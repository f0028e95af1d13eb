// Training of transition classifiers with libsvm (RBF C-SVC) and liblinear (L1R_LR).
//
// Pipeline of train_classifier: validate -> subsample per class -> standardise the selected
// features -> pick hyper-parameters by seeded, stratified k-fold cross-validation -> train the
// final model on all kept samples -> copy the library's model into a TransitionClassifier.
//
// Determinism: the fold split uses our own std::mt19937_64 (never the global rand()); libsvm
// without probability estimates draws no random numbers; liblinear's L1R_LR solver calls rand(),
// so every liblinear train() runs under one global mutex right after srand(derived seed).
#include "seqsync/learn/classifier.hpp"

#include <libsvm/svm.h>
#include <linear.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace seqsync {
namespace {

constexpr double kMinScale = 1e-12;   // below this a feature counts as constant (scale 1)
constexpr double kSvmCacheMb = 100.0;
constexpr double kLinearBias = 1.0;   // value of liblinear's appended bias feature

void discard_library_output(const char*) {}

// ---- deterministic seeds ----

// SplitMix64 finaliser: a well-mixed 64-bit function of its input.
std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Independent seed streams derived from the caller's seed: `stream` names the use (fold split,
// liblinear), `a` and `b` the grid point and fold.
constexpr std::uint64_t kFoldStream = 1;
constexpr std::uint64_t kLinearStream = 2;

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream, std::uint64_t a = 0,
                          std::uint64_t b = 0) {
  return mix64(mix64(mix64(seed ^ mix64(stream)) + a) + b);
}

// ---- training set ----

// The kept samples, standardised: m rows of p values (row-major) and their labels.
struct TrainingSet {
  int p = 0;
  std::vector<double> z;
  std::vector<int> y;

  int size() const { return static_cast<int>(y.size()); }
  const double* row(int i) const { return z.data() + static_cast<std::size_t>(i) * p; }
};

// Sorted distinct values of y.
std::vector<int> distinct_classes(const std::vector<int>& y) {
  std::vector<int> classes(y);
  std::sort(classes.begin(), classes.end());
  classes.erase(std::unique(classes.begin(), classes.end()), classes.end());
  return classes;
}

// Indices of the samples kept for training, ascending (time order preserved, so the libraries
// see the classes in order of first appearance). A class with n_c > k = max_per_class samples
// keeps its samples number floor(i * n_c / k), i = 0..k-1, counted within the class in the given
// order: k evenly spaced samples starting with the first, distinct because n_c / k > 1.
std::vector<int> subsample(const std::vector<int>& y, int max_per_class) {
  std::vector<int> kept;
  for (int cls : distinct_classes(y)) {
    std::vector<int> members;
    for (int i = 0; i < static_cast<int>(y.size()); ++i) {
      if (y[i] == cls) members.push_back(i);
    }
    const auto n_c = static_cast<std::int64_t>(members.size());
    const auto k = static_cast<std::int64_t>(max_per_class);
    if (n_c <= k) {
      kept.insert(kept.end(), members.begin(), members.end());
    } else {
      for (std::int64_t i = 0; i < k; ++i) kept.push_back(members[(i * n_c) / k]);
    }
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

// Mean and population standard deviation of each selected feature over the kept samples; a
// (near) constant feature gets scale 1 so standardising it yields 0 instead of inf/NaN.
void fit_standardisation(const Eigen::MatrixXd& X, const std::vector<int>& features,
                         const std::vector<int>& kept, Eigen::VectorXd& mean,
                         Eigen::VectorXd& scale) {
  const int p = static_cast<int>(features.size());
  const double m = static_cast<double>(kept.size());
  mean.resize(p);
  scale.resize(p);
  for (int j = 0; j < p; ++j) {
    double sum = 0.0;
    for (int i : kept) sum += X(features[j], i);
    const double mu = sum / m;
    double sq = 0.0;
    for (int i : kept) {
      const double d = X(features[j], i) - mu;
      sq += d * d;
    }
    const double sd = std::sqrt(sq / m);
    mean[j] = mu;
    scale[j] = sd < kMinScale ? 1.0 : sd;
  }
}

TrainingSet make_training_set(const Eigen::MatrixXd& X, const std::vector<int>& y,
                              const std::vector<int>& features, const std::vector<int>& kept,
                              const Eigen::VectorXd& mean, const Eigen::VectorXd& scale) {
  TrainingSet set;
  set.p = static_cast<int>(features.size());
  set.z.reserve(kept.size() * features.size());
  for (int i : kept) {
    for (int j = 0; j < set.p; ++j) set.z.push_back((X(features[j], i) - mean[j]) / scale[j]);
    set.y.push_back(y[i]);
  }
  return set;
}

// ---- cross-validation ----

// Stratified fold of each kept sample: each class's samples are shuffled with a seeded
// Fisher-Yates (our own mt19937_64; rng() % (i+1) is identical on every standard library, unlike
// std::uniform_int_distribution) and dealt round-robin, the deal continuing across classes so
// fold sizes differ by at most one.
std::vector<int> assign_folds(const std::vector<int>& y, int folds, std::uint64_t seed) {
  std::mt19937_64 rng(derive_seed(seed, kFoldStream));
  std::vector<int> fold(y.size(), 0);
  std::uint64_t dealt = 0;
  for (int cls : distinct_classes(y)) {
    std::vector<int> members;
    for (int i = 0; i < static_cast<int>(y.size()); ++i) {
      if (y[i] == cls) members.push_back(i);
    }
    for (std::size_t i = members.size(); i > 1; --i) {
      std::swap(members[i - 1], members[rng() % i]);
    }
    for (int i : members) fold[i] = static_cast<int>(dealt++ % static_cast<std::uint64_t>(folds));
  }
  return fold;
}

// The one class held by the samples `idx`, or -1 if they hold several (or none).
int single_class(const std::vector<int>& idx, const std::vector<int>& y) {
  if (idx.empty()) return -1;
  const int first = y[idx.front()];
  for (int i : idx) {
    if (y[i] != first) return -1;
  }
  return first;
}

// Number of samples predicted correctly when each fold is held out in turn.
// fit_predict(train_idx, test_idx, fold) trains on train_idx and returns how many of test_idx it
// classifies correctly. A training part with a single class (a rare class falling into one fold)
// predicts that class without a library call, as the final training would.
template <class FitPredict>
int count_cv_correct(const TrainingSet& set, const std::vector<int>& fold, int folds,
                     FitPredict&& fit_predict) {
  int correct = 0;
  std::vector<int> train_idx;
  std::vector<int> test_idx;
  for (int f = 0; f < folds; ++f) {
    train_idx.clear();
    test_idx.clear();
    for (int i = 0; i < set.size(); ++i) (fold[i] == f ? test_idx : train_idx).push_back(i);
    if (test_idx.empty() || train_idx.empty()) continue;
    const int only = single_class(train_idx, set.y);
    if (only >= 0) {
      for (int i : test_idx) correct += set.y[i] == only ? 1 : 0;
    } else {
      correct += fit_predict(train_idx, test_idx, f);
    }
  }
  return correct;
}

std::vector<int> all_indices(int m) {
  std::vector<int> idx(m);
  for (int i = 0; i < m; ++i) idx[i] = i;
  return idx;
}

std::vector<double> sorted_copy(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// ---- libsvm ----

struct SvmModelDeleter {
  void operator()(svm_model* model) const { svm_free_and_destroy_model(&model); }
};
using SvmModelPtr = std::unique_ptr<svm_model, SvmModelDeleter>;

// The kept samples as libsvm rows: every one of the p features (zeros too, so the support
// vectors read back densely), indices 1..p, terminated by index -1.
struct SvmRows {
  std::vector<svm_node> nodes;
  std::vector<svm_node*> rows;

  explicit SvmRows(const TrainingSet& set) {
    const int p = set.p;
    nodes.resize(static_cast<std::size_t>(set.size()) * (p + 1));
    rows.resize(set.size());
    for (int i = 0; i < set.size(); ++i) {
      svm_node* row = nodes.data() + static_cast<std::size_t>(i) * (p + 1);
      for (int j = 0; j < p; ++j) row[j] = svm_node{j + 1, set.row(i)[j]};
      row[p] = svm_node{-1, 0.0};
      rows[i] = row;
    }
  }
};

svm_parameter svm_params(double C, double gamma, double eps) {
  svm_parameter param{};
  param.svm_type = C_SVC;
  param.kernel_type = RBF;
  param.degree = 3;
  param.gamma = gamma;
  param.coef0 = 0.0;
  param.cache_size = kSvmCacheMb;
  param.eps = eps;
  param.C = C;
  param.nr_weight = 0;
  param.weight_label = nullptr;
  param.weight = nullptr;
  param.nu = 0.5;
  param.p = 0.1;
  param.shrinking = 1;
  param.probability = 0;
  return param;
}

// Trains a C-SVC on the samples `idx`. The model's SV rows point into `rows`, which must outlive
// it. svm_train draws no random numbers with probability off, so no lock is needed.
SvmModelPtr fit_svm(const SvmRows& rows, const std::vector<int>& y, const std::vector<int>& idx,
                    double C, double gamma, double eps) {
  std::vector<svm_node*> x;
  std::vector<double> labels;
  x.reserve(idx.size());
  labels.reserve(idx.size());
  for (int i : idx) {
    x.push_back(rows.rows[i]);
    labels.push_back(static_cast<double>(y[i]));
  }
  svm_problem prob{static_cast<int>(idx.size()), labels.data(), x.data()};
  svm_parameter param = svm_params(C, gamma, eps);
  if (const char* error = svm_check_parameter(&prob, &param)) {
    svm_destroy_param(&param);
    throw std::runtime_error(std::string("libsvm rejected the parameters: ") + error);
  }
  SvmModelPtr model(svm_train(&prob, &param));
  svm_destroy_param(&param);
  if (!model) throw std::runtime_error("libsvm: svm_train returned no model");
  return model;
}

// Copies a trained libsvm model into the classifier (dense SVs, sv_coef, rho, labels, nSV).
void copy_svm_model(const svm_model& model, int p, TransitionClassifier& c) {
  const int nr_class = model.nr_class;
  const int l = model.l;
  c.labels.assign(model.label, model.label + nr_class);
  c.n_sv.assign(model.nSV, model.nSV + nr_class);
  const int pairs = nr_class * (nr_class - 1) / 2;
  c.rho.resize(pairs);
  for (int k = 0; k < pairs; ++k) c.rho[k] = model.rho[k];
  c.sv = Eigen::MatrixXd::Zero(l, p);
  for (int i = 0; i < l; ++i) {
    for (const svm_node* node = model.SV[i]; node->index != -1; ++node) {
      c.sv(i, node->index - 1) = node->value;
    }
  }
  c.sv_coef.resize(nr_class - 1, l);
  for (int r = 0; r < nr_class - 1; ++r) {
    for (int i = 0; i < l; ++i) c.sv_coef(r, i) = model.sv_coef[r][i];
  }
}

// Grid search over (C, gamma) by cross-validation, then the final model on all kept samples.
// Grid order: C ascending (outer), gamma scale ascending (inner), whatever order the config
// lists them in; a point replaces the best only with strictly more correct CV predictions, so a
// tie keeps the smaller C, then the smaller gamma (the smoother model).
void train_svm(const TrainingSet& set, const std::vector<int>& fold,
               const ClassifierConfig& config, TransitionClassifier& c) {
  const SvmRows rows(set);
  const std::vector<double> Cs = sorted_copy(config.svm_C);
  const std::vector<double> scales = sorted_copy(config.svm_gamma_scale);
  int best_correct = -1;
  double best_C = Cs.front();
  double best_gamma = scales.front() / set.p;
  for (double C : Cs) {
    for (double scale : scales) {
      const double gamma = scale / set.p;
      const int correct = count_cv_correct(
          set, fold, config.folds,
          [&](const std::vector<int>& train_idx, const std::vector<int>& test_idx, int) {
            const SvmModelPtr model = fit_svm(rows, set.y, train_idx, C, gamma, config.eps);
            int hits = 0;
            for (int i : test_idx) {
              const double predicted = svm_predict(model.get(), rows.rows[i]);
              hits += static_cast<int>(predicted) == set.y[i] ? 1 : 0;
            }
            return hits;
          });
      if (correct > best_correct) {
        best_correct = correct;
        best_C = C;
        best_gamma = gamma;
      }
    }
  }
  const SvmModelPtr model =
      fit_svm(rows, set.y, all_indices(set.size()), best_C, best_gamma, config.eps);
  c.kind = ClassifierKind::svm;
  c.C = best_C;
  c.gamma = best_gamma;
  c.cv_accuracy = static_cast<double>(best_correct) / set.size();
  copy_svm_model(*model, set.p, c);
}

// ---- liblinear ----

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
LinearModelPtr fit_linear(const LinearRows& rows, const std::vector<int>& y,
                          const std::vector<int>& idx, int p, double C, double eps,
                          std::uint64_t rand_seed) {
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
    trained.reset(train(&prob, &param));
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
void train_sparse_lr(const TrainingSet& set, const std::vector<int>& fold,
                     const ClassifierConfig& config, std::uint64_t seed,
                     TransitionClassifier& c) {
  const LinearRows rows(set);
  const std::vector<double> Cs = sorted_copy(config.lr_C);
  int best_correct = -1;
  std::size_t best = 0;
  for (std::size_t g = 0; g < Cs.size(); ++g) {
    const int correct = count_cv_correct(
        set, fold, config.folds,
        [&](const std::vector<int>& train_idx, const std::vector<int>& test_idx, int f) {
          const LinearModelPtr trained =
              fit_linear(rows, set.y, train_idx, set.p, Cs[g], config.eps,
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

// Empty if every value is finite and positive, else what is wrong with the grid `name`.
std::string check_grid(const std::vector<double>& grid, const char* name) {
  if (grid.empty()) return std::string(name) + " must not be empty";
  for (double v : grid) {
    if (!(std::isfinite(v) && v > 0.0)) return std::string(name) + " values must be positive";
  }
  return "";
}

// Throws std::invalid_argument unless X, y and features fit together.
void check_inputs(const Eigen::MatrixXd& X, const std::vector<int>& y,
                  const std::vector<int>& features) {
  if (y.empty()) throw std::invalid_argument("train_classifier: no samples (n == 0)");
  if (static_cast<Eigen::Index>(y.size()) != X.cols()) {
    throw std::invalid_argument("train_classifier: y has " + std::to_string(y.size()) +
                                " labels but X has " + std::to_string(X.cols()) + " samples");
  }
  for (int label : y) {
    if (label < 0) {
      throw std::invalid_argument("train_classifier: negative class label " +
                                  std::to_string(label));
    }
  }
  for (int f : features) {
    if (f < 0 || f >= X.rows()) {
      throw std::invalid_argument("train_classifier: feature index " + std::to_string(f) +
                                  " outside X's " + std::to_string(X.rows()) + " rows");
    }
    if (!X.row(f).allFinite()) {
      throw std::invalid_argument("train_classifier: feature " + std::to_string(f) +
                                  " holds a non-finite value");
    }
  }
}

}  // namespace

std::string check(const ClassifierConfig& config) {
  if (config.max_samples_per_class < 2) return "max_samples_per_class must be at least 2";
  if (config.folds < 2) return "folds must be at least 2";
  if (!(std::isfinite(config.eps) && config.eps > 0.0)) return "eps must be positive";
  for (const auto& [grid, name] : {std::pair{&config.svm_C, "svm_C"},
                                   std::pair{&config.svm_gamma_scale, "svm_gamma_scale"},
                                   std::pair{&config.lr_C, "lr_C"}}) {
    std::string problem = check_grid(*grid, name);
    if (!problem.empty()) return problem;
  }
  return "";
}

void silence_libraries() {
  static std::once_flag once;
  std::call_once(once, [] {
    svm_set_print_string_function(&discard_library_output);
    set_print_string_function(&discard_library_output);
  });
}

FeatureScaling fit_feature_scaling(const Eigen::MatrixXd& X) {
  FeatureScaling s;
  const Eigen::Index P = X.rows(), n = X.cols();
  s.mean = Eigen::VectorXd::Zero(P);
  s.scale = Eigen::VectorXd::Ones(P);
  if (n == 0) return s;
  for (Eigen::Index f = 0; f < P; ++f) {
    const double mu = X.row(f).mean();
    const double var = (X.row(f).array() - mu).square().sum() / static_cast<double>(n);
    const double sd = std::sqrt(var);
    s.mean[f] = mu;
    s.scale[f] = sd < kMinScale ? 1.0 : sd;
  }
  return s;
}

TransitionClassifier train_classifier(const Eigen::MatrixXd& X, const std::vector<int>& y,
                                      const std::vector<int>& features,
                                      const ClassifierConfig& config, std::uint64_t seed,
                                      const FeatureScaling* scaling) {
  if (const std::string problem = check(config); !problem.empty()) {
    throw std::invalid_argument("train_classifier: invalid config: " + problem);
  }
  check_inputs(X, y, features);
  silence_libraries();

  TransitionClassifier c;
  c.features = features;
  const std::vector<int> kept = subsample(y, config.max_samples_per_class);
  if (scaling != nullptr) {
    c.mean.resize(static_cast<Eigen::Index>(features.size()));
    c.scale.resize(static_cast<Eigen::Index>(features.size()));
    for (size_t j = 0; j < features.size(); ++j) {
      if (features[j] >= scaling->mean.size() || features[j] >= scaling->scale.size() ||
          !(scaling->scale[features[j]] > 0.0))
        throw std::invalid_argument("train_classifier: scaling does not cover feature " + std::to_string(features[j]));
      c.mean[static_cast<Eigen::Index>(j)] = scaling->mean[features[j]];
      c.scale[static_cast<Eigen::Index>(j)] = scaling->scale[features[j]];
    }
  } else {
    fit_standardisation(X, features, kept, c.mean, c.scale);
  }

  const std::vector<int> classes = distinct_classes(y);
  if (classes.size() == 1) {
    c.kind = ClassifierKind::constant;
    // No library model: labels, C, gamma and cv_accuracy keep their defaults (labels empty),
    // which is also what a constant classifier read back from a model file holds.
    c.constant_class = classes.front();
    return c;
  }
  if (features.empty()) {
    throw std::invalid_argument("train_classifier: no features to separate " +
                                std::to_string(classes.size()) + " classes");
  }

  const TrainingSet set = make_training_set(X, y, features, kept, c.mean, c.scale);
  const std::vector<int> fold = assign_folds(set.y, config.folds, seed);
  if (config.type == ClassifierType::svm) {
    train_svm(set, fold, config, c);
  } else {
    train_sparse_lr(set, fold, config, seed, c);
  }
  return c;
}

}  // namespace seqsync
