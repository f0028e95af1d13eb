// Transition classifiers (thesis 2.5, Algorithm 3): one per sequence-graph node, deciding at each
// sample whether the flow stays in its MP or switches to one of the node's successors.
// Training uses libsvm (RBF SVM) or liblinear (L1-regularised logistic regression); evaluation is
// seqsync's own, allocation-free code (decision.hpp), checked against the libraries' to 1e-9.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace seqsync {

enum class ClassifierType { svm, sparse_lr };

// What a node's classifier is:
//   terminal: the node has no successor; it never switches.
//   constant: training data held a single class (e.g. a node with one successor and no data on
//             one side); it always answers that class.
//   svm, sparse_lr: a trained model.
enum class ClassifierKind { terminal, constant, svm, sparse_lr };

// Class labels: 0 = stay, k >= 1 = switch to the node's successor k-1.
inline constexpr int kStay = 0;

// A trained classifier, in the form the model file stores and the executor evaluates.
struct TransitionClassifier {
  ClassifierKind kind = ClassifierKind::terminal;
  int constant_class = kStay;    // for kind == constant

  // Input: x_full is the whole feature vector; the classifier reads x_full[features[j]],
  // standardised as (x - mean[j]) / scale[j].
  std::vector<int> features;
  Eigen::VectorXd mean, scale;   // size = features.size()

  // Class labels of the model's classes, in the library's internal order (svm: libsvm's
  // model->label; sparse_lr: liblinear's model->label).
  std::vector<int> labels;

  // Hyper-parameters that were chosen (recorded for provenance; C for both, gamma for svm).
  double C = 1.0;
  double gamma = 0.0;
  double cv_accuracy = 0.0;      // cross-validated accuracy of the chosen hyper-parameters

  // svm (libsvm C-SVC, RBF kernel exp(-gamma |x - sv|^2), one-vs-one):
  Eigen::MatrixXd sv;            // l x p support vectors (standardised), one row each
  Eigen::MatrixXd sv_coef;       // (nr_class - 1) x l, as libsvm's sv_coef
  std::vector<int> n_sv;         // nr_class: support vectors per class, as libsvm's nSV
  Eigen::VectorXd rho;           // nr_class*(nr_class-1)/2, as libsvm's rho

  // sparse_lr (liblinear L1R_LR): decision value of class row r = w.row(r) . z + bias_w[r].
  // For two classes liblinear keeps one row (positive = labels[0]).
  Eigen::MatrixXd w;             // nr_w x p
  Eigen::VectorXd bias_w;        // nr_w

  int num_classes() const { return static_cast<int>(labels.size()); }
};

// Training settings. Subsampling: each class keeps at most max_samples_per_class samples, taken
// evenly spaced in the order given (time order), so long demonstrations cost what short ones do.
struct ClassifierConfig {
  ClassifierType type = ClassifierType::svm;
  int max_samples_per_class = 300;
  int folds = 3;                                       // cross-validation folds (seeded split)
  std::vector<double> svm_C = {1.0, 10.0, 100.0};
  std::vector<double> svm_gamma_scale = {0.3, 1.0, 3.0};  // gamma = scale / p (p = #features)
  std::vector<double> lr_C = {0.1, 1.0, 10.0};
  double eps = 1e-3;                                   // solver tolerance (libsvm and liblinear)
  // Standardise with the whole demonstration set's mean and spread (true) rather than the node's
  // own training data (false). A feature that barely moves in one node's data (a hand resting at
  // its goal) would otherwise get a tiny scale, and millimetres of difference in closed loop would
  // flip the decision.
  bool set_scaling = true;
};

// A fixed standardisation of the whole feature vector: z_f = (x_f - mean[f]) / scale[f].
struct FeatureScaling {
  Eigen::VectorXd mean, scale;
};

// The mean and population standard deviation of every row of X (P x n); a (near) constant row
// gets scale 1.
FeatureScaling fit_feature_scaling(const Eigen::MatrixXd& X);

// Checks a config; returns an empty string when valid, otherwise what is wrong.
std::string check(const ClassifierConfig& config);

// Trains one classifier. X: P x n samples (one column each) of the *whole* feature vector;
// y: n class labels (kStay or successor k >= 1); features: indices of the rows of X the
// classifier uses. Deterministic: the result depends only on the inputs and `seed`, also when
// several threads train at once (liblinear's rand() calls are serialised under a lock and seeded).
// Returns kind == constant when y holds one class only.
// `scaling`, when given, fixes the standardisation (its entries for `features` are used) instead of
// fitting it to the (subsampled) training data.
TransitionClassifier train_classifier(const Eigen::MatrixXd& X, const std::vector<int>& y,
                                      const std::vector<int>& features,
                                      const ClassifierConfig& config, std::uint64_t seed,
                                      const FeatureScaling* scaling = nullptr);

// Silences libsvm's and liblinear's printing to stdout (idempotent, thread-safe).
void silence_libraries();

}  // namespace seqsync
