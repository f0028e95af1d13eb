// Training of transition classifiers, the part every classifier type shares.
//
// Pipeline of train_classifier: validate -> subsample per class -> standardise the selected
// features -> seeded, stratified fold split -> the type's row (classifier_registry.hpp) picks its
// hyper-parameters by cross-validation and trains the final model on all kept samples.
//
// Determinism: the fold split uses our own std::mt19937_64 seeded by derive_seed(seed,
// kFoldStream) (never the global rand()); each row documents its own randomness (libsvm without
// probability estimates and the progress row draw none; liblinear's solver is seeded per call).
#include "seqsync/learn/classifier.hpp"

#include <libsvm/svm.h>
#include <linear.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "classifiers/cross_validation.hpp"
#include "seqsync/learn/classifier_registry.hpp"

namespace seqsync {
namespace {

constexpr double kMinScale = 1e-12;  // below this a feature counts as constant (scale 1)

void discard_library_output(const char*) {}

// ---- training set ----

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
void fit_standardisation(const Eigen::MatrixXd& X, const std::vector<int>& features, const std::vector<int>& kept,
                         Eigen::VectorXd& mean, Eigen::VectorXd& scale) {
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

TrainingSet make_training_set(const Eigen::MatrixXd& X, const std::vector<int>& y, const std::vector<int>& features,
                              const std::vector<int>& kept, const Eigen::VectorXd& mean, const Eigen::VectorXd& scale,
                              const SamplePhase& phase) {
  TrainingSet set;
  set.p = static_cast<int>(features.size());
  set.z.reserve(kept.size() * features.size());
  for (int i : kept) {
    for (int j = 0; j < set.p; ++j) set.z.push_back((X(features[j], i) - mean[j]) / scale[j]);
    set.y.push_back(y[i]);
    set.progress.push_back(phase.progress[static_cast<size_t>(i)]);
    set.toward.push_back(phase.toward[static_cast<size_t>(i)]);
  }
  return set;
}

// The phase of samples in time order (train_classifier's documented default): a run of kStay
// samples followed by class k ramps from 0 (its first sample) to 1 (its last) towards k; a run
// followed by no switch ramps towards no successor; switch samples have no phase.
SamplePhase phase_from_order(const std::vector<int>& y) {
  const int n = static_cast<int>(y.size());
  SamplePhase phase{std::vector<double>(y.size(), NAN), std::vector<int>(y.size(), kStay)};
  for (int a = 0; a < n;) {
    if (y[a] != kStay) {
      ++a;
      continue;
    }
    int b = a;
    while (b < n && y[b] == kStay) ++b;
    const int toward = b < n ? y[b] : kStay;
    for (int i = a; i < b; ++i) {
      phase.progress[static_cast<size_t>(i)] = b - 1 > a ? static_cast<double>(i - a) / (b - 1 - a) : 1.0;
      phase.toward[static_cast<size_t>(i)] = toward;
    }
    a = b;
  }
  return phase;
}

// Throws std::invalid_argument unless `phase` has one entry per sample, each a progress in
// [0, 1] or NaN and a class >= 0.
void check_phase(const SamplePhase& phase, size_t n) {
  if (phase.progress.size() != n || phase.toward.size() != n)
    throw std::invalid_argument("train_classifier: phase needs one progress and one successor per sample");
  for (size_t i = 0; i < n; ++i) {
    const double v = phase.progress[i];
    if (!std::isnan(v) && !(v >= 0.0 && v <= 1.0))
      throw std::invalid_argument("train_classifier: progress " + std::to_string(v) + " outside [0, 1]");
    if (phase.toward[i] < 0) throw std::invalid_argument("train_classifier: negative successor class");
  }
}

// ---- cross-validation ----

// Stratified fold of each kept sample: each class's samples are shuffled with a seeded
// Fisher-Yates (our own mt19937_64; rng() % (i+1) is identical on every standard library, unlike
// std::uniform_int_distribution) and dealt round-robin, the deal continuing across classes so
// fold sizes differ by at most one.
std::vector<int> assign_folds(const std::vector<int>& y, int folds, std::uint64_t seed) {
  std::mt19937_64 rng(derive_seed(seed, classifier_detail::kFoldStream));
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

// Empty if every value is finite and positive, else what is wrong with the grid `name`.
std::string check_grid(const std::vector<double>& grid, const char* name) {
  if (grid.empty()) return std::string(name) + " must not be empty";
  for (double v : grid) {
    if (!(std::isfinite(v) && v > 0.0)) return std::string(name) + " values must be positive";
  }
  return "";
}

// Throws std::invalid_argument unless X, y and features fit together.
void check_inputs(const Eigen::MatrixXd& X, const std::vector<int>& y, const std::vector<int>& features) {
  if (y.empty()) throw std::invalid_argument("train_classifier: no samples (n == 0)");
  if (static_cast<Eigen::Index>(y.size()) != X.cols()) {
    throw std::invalid_argument("train_classifier: y has " + std::to_string(y.size()) + " labels but X has " +
                                std::to_string(X.cols()) + " samples");
  }
  for (int label : y) {
    if (label < 0) {
      throw std::invalid_argument("train_classifier: negative class label " + std::to_string(label));
    }
  }
  for (int f : features) {
    if (f < 0 || f >= X.rows()) {
      throw std::invalid_argument("train_classifier: feature index " + std::to_string(f) + " outside X's " +
                                  std::to_string(X.rows()) + " rows");
    }
    if (!X.row(f).allFinite()) {
      throw std::invalid_argument("train_classifier: feature " + std::to_string(f) + " holds a non-finite value");
    }
  }
}

}  // namespace

std::string check(const ClassifierConfig& config) {
  if (config.max_samples_per_class < 2) return "max_samples_per_class must be at least 2";
  if (config.folds < 2) return "folds must be at least 2";
  if (!(std::isfinite(config.eps) && config.eps > 0.0)) return "eps must be positive";
  for (const auto& [grid, name] :
       {std::pair{&config.svm_C, "svm_C"}, std::pair{&config.svm_gamma_scale, "svm_gamma_scale"},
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

FeatureScaling fit_feature_scaling(const Eigen::MatrixXd& X) { return fit_feature_scaling({&X}, X.rows()); }

// Each feature's sums add the samples one after the other, the first sample first (Eigen's
// reduction of a matrix row: the mean is that sum over n, the variance the same of the squared
// deviations over n), all features side by side in one pass over each column.
FeatureScaling fit_feature_scaling(const std::vector<const Eigen::MatrixXd*>& blocks, Eigen::Index P) {
  FeatureScaling s;
  s.mean = Eigen::VectorXd::Zero(P);
  s.scale = Eigen::VectorXd::Ones(P);
  Eigen::Index n = 0;
  for (const Eigen::MatrixXd* b : blocks) {
    if (b->rows() != P) throw std::invalid_argument("fit_feature_scaling: a block without P rows");
    n += b->cols();
  }
  if (n == 0) return s;
  Eigen::VectorXd sum(P);
  bool first = true;
  for (const Eigen::MatrixXd* b : blocks)
    for (Eigen::Index i = 0; i < b->cols(); ++i) {
      if (first)
        sum = b->col(i);
      else
        sum += b->col(i);
      first = false;
    }
  const Eigen::VectorXd mean = sum / static_cast<double>(n);
  Eigen::VectorXd squares = Eigen::VectorXd::Zero(P);
  for (const Eigen::MatrixXd* b : blocks)
    for (Eigen::Index i = 0; i < b->cols(); ++i) squares.array() += (b->col(i) - mean).array().square();
  for (Eigen::Index f = 0; f < P; ++f) {
    const double sd = std::sqrt(squares[f] / static_cast<double>(n));
    s.mean[f] = mean[f];
    s.scale[f] = sd < kMinScale ? 1.0 : sd;
  }
  return s;
}

TransitionClassifier train_classifier(const Eigen::MatrixXd& X, const std::vector<int>& y,
                                      const std::vector<int>& features, const ClassifierConfig& config,
                                      std::uint64_t seed, const FeatureScaling* scaling, const SamplePhase* phase) {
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
    throw std::invalid_argument("train_classifier: no features to separate " + std::to_string(classes.size()) +
                                " classes");
  }

  if (phase != nullptr) check_phase(*phase, y.size());
  const TrainingSet set =
      make_training_set(X, y, features, kept, c.mean, c.scale, phase != nullptr ? *phase : phase_from_order(y));
  const std::vector<int> fold = assign_folds(set.y, config.folds, seed);
  classifier_row(config.type).train(set, fold, config, seed, c);
  return c;
}

}  // namespace seqsync
