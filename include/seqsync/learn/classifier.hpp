// Transition classifiers (thesis 2.5, Algorithm 3): one per sequence-graph node, deciding at each
// sample whether the flow stays in its MP or switches to one of the node's successors.
// The classifier types are rows of one table (classifier_registry.hpp): RBF SVM (libsvm), sparse
// (L1) logistic regression (liblinear) and progress prediction (ridge regression of the MP's phase).
// Evaluation is seqsync's own, allocation-free code (decision.hpp), checked against the libraries'.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace seqsync {

// The registered classifier types: one X(identifier) per row of the classifier table, whose row
// (name, training, decision, model-file fields, help) lives in src/learn/classifiers/<id>.cpp.
// Adding a classifier adds its line here and its file there; the enums below, the CLI choices,
// the Python checks, the model-file reader and writer and every error text derive from the table.
#define SEQSYNC_CLASSIFIERS(X) \
  X(svm)                       \
  X(sparse_lr)                 \
  X(progress)

#define SEQSYNC_CLASSIFIER_ENUM_ENTRY(id) id,
enum class ClassifierType { SEQSYNC_CLASSIFIERS(SEQSYNC_CLASSIFIER_ENUM_ENTRY) };

// What a node's classifier is:
//   terminal: the node has no successor; it never switches.
//   constant: training data held a single class (e.g. a node with one successor and no data on
//             one side); it always answers that class.
//   one entry per registered classifier type (svm, sparse_lr, progress): a trained model.
enum class ClassifierKind { terminal, constant, SEQSYNC_CLASSIFIERS(SEQSYNC_CLASSIFIER_ENUM_ENTRY) };
#undef SEQSYNC_CLASSIFIER_ENUM_ENTRY

// Whether a kind is a trained model (a row of the classifier table), not terminal or constant.
constexpr bool is_trained(ClassifierKind k) { return k != ClassifierKind::terminal && k != ClassifierKind::constant; }
// The kind a trained classifier of a type has.
constexpr ClassifierKind kind_of(ClassifierType t) { return static_cast<ClassifierKind>(static_cast<int>(t) + 2); }

// Class labels: 0 = stay, k >= 1 = switch to the node's successor k-1.
inline constexpr int kStay = 0;

// A trained classifier, in the form the model file stores and the executor evaluates.
struct TransitionClassifier {
  ClassifierKind kind = ClassifierKind::terminal;
  int constant_class = kStay;  // for kind == constant

  // Input: x_full is the whole feature vector; the classifier reads x_full[features[j]],
  // standardised as (x - mean[j]) / scale[j].
  std::vector<int> features;
  Eigen::VectorXd mean, scale;  // size = features.size()

  // Class labels of the model's classes, in the library's internal order (svm: libsvm's
  // model->label; sparse_lr: liblinear's model->label; progress: kStay, then the successors
  // with training data, ascending).
  std::vector<int> labels;

  // Hyper-parameters that were chosen (recorded for provenance; C for both, gamma for svm).
  double C = 1.0;
  double gamma = 0.0;
  double cv_accuracy = 0.0;  // cross-validated accuracy of the chosen hyper-parameters

  // svm (libsvm C-SVC, RBF kernel exp(-gamma |x - sv|^2), one-vs-one):
  Eigen::MatrixXd sv;       // l x p support vectors (standardised), one row each
  Eigen::MatrixXd sv_coef;  // (nr_class - 1) x l, as libsvm's sv_coef
  std::vector<int> n_sv;    // nr_class: support vectors per class, as libsvm's nSV
  Eigen::VectorXd rho;      // nr_class*(nr_class-1)/2, as libsvm's rho

  // sparse_lr (liblinear L1R_LR): decision value of class row r = w.row(r) . z + bias_w[r].
  // For two classes liblinear keeps one row (positive = labels[0]).
  Eigen::MatrixXd w;       // nr_w x p
  Eigen::VectorXd bias_w;  // nr_w
  // progress (kernel ridge regression, RBF kernel exp(-gamma |z - sv_i|^2) on the l training
  // points sv): row r = 0..k-2 predicts the MP's progress towards successor labels[r + 1] (0 at the
  // MP's start, 1 at the switch), bias_w[r] + sum_i sv_coef(r, i) k(z, sv_i); the flow switches to
  // labels[r + 1] once that reaches threshold[r] (the largest margin wins).
  Eigen::VectorXd threshold;  // k - 1 (progress only)

  int num_classes() const { return static_cast<int>(labels.size()); }
};

// Training settings (the grids of the other types are not used by progress, whose ridge
// regularisation grid is fixed in its row: src/learn/classifiers/progress.cpp). Subsampling: each class keeps at most
// max_samples_per_class samples, taken evenly spaced in the order given (time order), so long demonstrations cost what
// short ones do.
struct ClassifierConfig {
  ClassifierType type = ClassifierType::svm;
  int max_samples_per_class = 300;
  int folds = 3;  // cross-validation folds (seeded split)
  std::vector<double> svm_C = {1.0, 10.0, 100.0};
  std::vector<double> svm_gamma_scale = {0.3, 1.0, 3.0};  // gamma = scale / p (p = #features)
  std::vector<double> lr_C = {0.1, 1.0, 10.0};
  double eps = 1e-3;  // solver tolerance (libsvm and liblinear)
  // Standardise with the whole demonstration set's mean and spread (true) rather than the node's
  // own training data (false). A feature that barely moves in one node's data (a hand resting at
  // its goal) would otherwise get a tiny scale, and millimetres of difference in closed loop would
  // flip the decision.
  bool set_scaling = true;
  // With set scaling: the task-space positions (every feature named *.x, *.y or *.z that is not a
  // contact: hands and objects) share one scale, the root mean square of their spreads, so the
  // kernel measures distance in metres (true, "scaling": "metric"), rather than each its own
  // (false, "set"). An axis that moves only by the teacher's jitter (the tray across the table:
  // +-1 cm) would otherwise weigh as much as one the task moves along (the carry: 0.30 m), and the
  // demonstrations' switch states become isolated points that a closed loop never reaches.
  bool metric_positions = true;
};

// A fixed standardisation of the whole feature vector: z_f = (x_f - mean[f]) / scale[f].
struct FeatureScaling {
  Eigen::VectorXd mean, scale;
};

// The mean and population standard deviation of every row of X (P x n); a (near) constant row
// gets scale 1.
FeatureScaling fit_feature_scaling(const Eigen::MatrixXd& X);
// The same over the columns of `blocks` (each P x n_b) in order, as if they were one matrix: the
// demonstrations of a set, without copying them. Bit for bit the single matrix's result.
FeatureScaling fit_feature_scaling(const std::vector<const Eigen::MatrixXd*>& blocks, Eigen::Index P);

// Checks a config; returns an empty string when valid, otherwise what is wrong.
std::string check(const ClassifierConfig& config);

// Trains one classifier. X: P x n samples (one column each) of the *whole* feature vector;
// y: n class labels (kStay or successor k >= 1); features: indices of the rows of X the
// classifier uses. Deterministic: the result depends only on the inputs and `seed`, also when
// several threads train at once (liblinear's rand() calls are serialised under a lock and seeded).
// Returns kind == constant when y holds one class only.
// `scaling`, when given, fixes the standardisation (its entries for `features` are used) instead of
// fitting it to the (subsampled) training data.
// `phase`, when given (the progress classifier uses it; the others ignore it): per sample, the MP's
// progress and the successor it progresses towards (SamplePhase). Without it, the phase is derived
// from y in the order given: a run of kStay samples followed by class k ramps from 0 to 1 towards
// k; samples of a run not followed by a switch progress towards no successor.
struct SamplePhase {
  std::vector<double> progress;  // n values in [0, 1], or NaN where unknown (after the switch)
  std::vector<int> toward;       // n successor classes k >= 1, or kStay (towards none)
};
TransitionClassifier train_classifier(const Eigen::MatrixXd& X, const std::vector<int>& y,
                                      const std::vector<int>& features, const ClassifierConfig& config,
                                      std::uint64_t seed, const FeatureScaling* scaling = nullptr,
                                      const SamplePhase* phase = nullptr);

// Silences libsvm's and liblinear's printing to stdout (idempotent, thread-safe).
void silence_libraries();

}  // namespace seqsync
