// Allocation-free evaluation of transition classifiers (real-time path).
//
// The shared part: standardise the inputs, then the classifier's row (classifier_registry.hpp)
// computes its decision values and picks the label. The svm and sparse-lr rows follow libsvm's
// svm_predict_values and liblinear's predict_values term by term, in the same summation order, so
// the decision values agree with the libraries' to rounding (in practice bit for bit) and the
// chosen label matches theirs, ties included. Only plain loops over preallocated scratch: no heap
// allocation, no exceptions.
#include "seqsync/learn/decision.hpp"

#include <cassert>

#include "seqsync/learn/classifier_registry.hpp"

namespace seqsync {
namespace {

// z[j] = (x_full[features[j]] - mean[j]) / scale[j], the inputs the model was trained on.
void standardise(const TransitionClassifier& c, const double* x_full, Eigen::VectorXd& z) noexcept {
  const int p = static_cast<int>(c.features.size());
  for (int j = 0; j < p; ++j) z[j] = (x_full[c.features[j]] - c.mean[j]) / c.scale[j];
}

}  // namespace

// Grows (never shrinks) every buffer to what c needs, so one scratch serves many classifiers.
void DecisionScratch::reserve(const TransitionClassifier& c) {
  const ClassifierRow* row = classifier_row(c.kind);
  const auto p = static_cast<Eigen::Index>(c.features.size());
  const Eigen::Index n_dec = num_decision_values(c);
  const Eigen::Index n_class = c.num_classes();
  const Eigen::Index work = row != nullptr ? row->work_size(c) : 0;
  if (z.size() < p) z.resize(p);
  if (kernel.size() < work) kernel.resize(work);
  if (dec.size() < n_dec) dec.resize(n_dec);
  if (votes.size() < n_class) votes.resize(n_class);
}

int num_decision_values(const TransitionClassifier& c) noexcept {
  const ClassifierRow* row = classifier_row(c.kind);
  return row != nullptr ? row->num_decision_values(c) : 0;
}

int decision_values(const TransitionClassifier& c, const double* x_full, DecisionScratch& scratch) noexcept {
  const ClassifierRow* row = classifier_row(c.kind);
  if (row == nullptr) return 0;
  assert(scratch.z.size() >= static_cast<Eigen::Index>(c.features.size()));
  assert(scratch.dec.size() >= row->num_decision_values(c));
  assert(scratch.kernel.size() >= row->work_size(c));
  standardise(c, x_full, scratch.z);
  row->values(c, scratch);
  return row->num_decision_values(c);
}

// terminal -> kStay; constant -> its class; a trained kind -> its row's choice (libsvm's vote,
// liblinear's sign or first maximum, progress's threshold rule).
int decide(const TransitionClassifier& c, const double* x_full, DecisionScratch& scratch) noexcept {
  if (c.kind == ClassifierKind::terminal) return kStay;
  if (c.kind == ClassifierKind::constant) return c.constant_class;
  const ClassifierRow* row = classifier_row(c.kind);
  if (row == nullptr) return kStay;
  assert(scratch.votes.size() >= c.num_classes());
  decision_values(c, x_full, scratch);
  return row->choose(c, scratch);
}

}  // namespace seqsync
