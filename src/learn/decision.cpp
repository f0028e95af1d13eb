// Allocation-free evaluation of transition classifiers (real-time path).
//
// The arithmetic follows libsvm's svm_predict_values and liblinear's predict_values term by term,
// in the same summation order, so the decision values agree with the libraries' to rounding (in
// practice bit for bit) and the chosen label matches theirs, ties included. Only plain loops over
// preallocated scratch: no heap allocation, no exceptions.
#include "seqsync/learn/decision.hpp"

#include <cassert>
#include <cmath>
#include <cstddef>

namespace seqsync {
namespace {

// z[j] = (x_full[features[j]] - mean[j]) / scale[j], the inputs the model was trained on.
void standardise(const TransitionClassifier& c, const double* x_full, Eigen::VectorXd& z) {
  const int p = static_cast<int>(c.features.size());
  for (int j = 0; j < p; ++j) z[j] = (x_full[c.features[j]] - c.mean[j]) / c.scale[j];
}

// libsvm's one-vs-one decision values: RBF kernel against every SV, then for each class pair
// (i < j, row-major) the class-i SVs weighted by sv_coef row j-1 plus the class-j SVs weighted
// by sv_coef row i, minus rho.
// The squared distances are accumulated feature by feature over all SVs at once: sv is column
// major, so the inner loop runs over contiguous memory and vectorises, while each SV's sum still
// adds its terms in libsvm's order (feature 0 first), so the values stay bit for bit.
void svm_values(const TransitionClassifier& c, DecisionScratch& s) {
  const Eigen::Index l = c.sv.rows();
  const Eigen::Index p = c.sv.cols();
  double* const dist = s.kernel.data();
  for (Eigen::Index i = 0; i < l; ++i) dist[i] = 0.0;
  for (Eigen::Index j = 0; j < p; ++j) {
    const double zj = s.z[j];
    const double* const column = c.sv.col(j).data();
    for (Eigen::Index i = 0; i < l; ++i) {
      const double d = zj - column[i];
      dist[i] += d * d;
    }
  }
  for (Eigen::Index i = 0; i < l; ++i) dist[i] = std::exp(-c.gamma * dist[i]);
  const int nr_class = c.num_classes();
  int pair = 0;
  int start_i = 0;
  for (int i = 0; i < nr_class; ++i) {
    int start_j = start_i + c.n_sv[i];
    for (int j = i + 1; j < nr_class; ++j) {
      double sum = 0.0;
      for (int k = 0; k < c.n_sv[i]; ++k) {
        sum += c.sv_coef(j - 1, start_i + k) * s.kernel[start_i + k];
      }
      for (int k = 0; k < c.n_sv[j]; ++k) {
        sum += c.sv_coef(i, start_j + k) * s.kernel[start_j + k];
      }
      sum -= c.rho[pair];
      s.dec[pair++] = sum;
      start_j += c.n_sv[j];
    }
    start_i += c.n_sv[i];
  }
}

// liblinear's decision values: w.row(r) . z accumulated feature by feature, then the bias
// feature's term (bias_w already holds weight * bias value).
void linear_values(const TransitionClassifier& c, DecisionScratch& s) {
  const Eigen::Index nr_w = c.w.rows();
  const Eigen::Index p = c.w.cols();
  for (Eigen::Index r = 0; r < nr_w; ++r) {
    double sum = 0.0;
    for (Eigen::Index j = 0; j < p; ++j) sum += c.w(r, j) * s.z[j];
    sum += c.bias_w[r];
    s.dec[r] = sum;
  }
}

// Index of the first maximum of v[0..n).
template <class Vector>
int first_argmax(const Vector& v, int n) {
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (v[i] > v[best]) best = i;
  }
  return best;
}

}  // namespace

// Grows (never shrinks) every buffer to what c needs, so one scratch serves many classifiers.
void DecisionScratch::reserve(const TransitionClassifier& c) {
  const auto p = static_cast<Eigen::Index>(c.features.size());
  const Eigen::Index n_dec = num_decision_values(c);
  const Eigen::Index n_class = c.num_classes();
  if (z.size() < p) z.resize(p);
  if (kernel.size() < c.sv.rows()) kernel.resize(c.sv.rows());
  if (dec.size() < n_dec) dec.resize(n_dec);
  if (votes.size() < n_class) votes.resize(n_class);
}

int num_decision_values(const TransitionClassifier& c) {
  const int nr_class = c.num_classes();
  switch (c.kind) {
    case ClassifierKind::svm:
      return nr_class * (nr_class - 1) / 2;
    case ClassifierKind::sparse_lr:
      // liblinear keeps a single weight row for two classes (not for Crammer-Singer, unused).
      return nr_class == 2 ? 1 : nr_class;
    case ClassifierKind::terminal:
    case ClassifierKind::constant:
      break;
  }
  return 0;
}

int decision_values(const TransitionClassifier& c, const double* x_full,
                    DecisionScratch& scratch) {
  if (c.kind != ClassifierKind::svm && c.kind != ClassifierKind::sparse_lr) return 0;
  assert(scratch.z.size() >= static_cast<Eigen::Index>(c.features.size()));
  assert(scratch.dec.size() >= num_decision_values(c));
  standardise(c, x_full, scratch.z);
  if (c.kind == ClassifierKind::svm) {
    assert(scratch.kernel.size() >= c.sv.rows());
    svm_values(c, scratch);
  } else {
    linear_values(c, scratch);
  }
  return num_decision_values(c);
}

// Label choice as the libraries make it: libsvm votes once per pair (dec > 0 -> class i, else
// class j) and takes the first class with most votes; liblinear takes the sign for two classes
// (dec > 0 -> label[0]) and the first largest value otherwise.
int decide(const TransitionClassifier& c, const double* x_full, DecisionScratch& scratch) {
  switch (c.kind) {
    case ClassifierKind::terminal:
      return kStay;
    case ClassifierKind::constant:
      return c.constant_class;
    case ClassifierKind::svm: {
      decision_values(c, x_full, scratch);
      const int nr_class = c.num_classes();
      assert(scratch.votes.size() >= nr_class);
      for (int i = 0; i < nr_class; ++i) scratch.votes[i] = 0;
      int pair = 0;
      for (int i = 0; i < nr_class; ++i) {
        for (int j = i + 1; j < nr_class; ++j) {
          ++scratch.votes[scratch.dec[pair++] > 0 ? i : j];
        }
      }
      return c.labels[static_cast<std::size_t>(first_argmax(scratch.votes, nr_class))];
    }
    case ClassifierKind::sparse_lr: {
      decision_values(c, x_full, scratch);
      const int nr_class = c.num_classes();
      if (nr_class == 2) return scratch.dec[0] > 0 ? c.labels[0] : c.labels[1];
      return c.labels[static_cast<std::size_t>(first_argmax(scratch.dec, nr_class))];
    }
  }
  return kStay;
}

}  // namespace seqsync
