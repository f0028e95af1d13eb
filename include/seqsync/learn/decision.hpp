// Allocation-free evaluation of transition classifiers, for the real-time executor.
// libsvm's and liblinear's predict functions allocate on every call; these do not.
#pragma once

#include "seqsync/learn/classifier.hpp"

namespace seqsync {

// Preallocated work space for evaluating classifiers; reserve() it once for every classifier
// it will serve (it grows to the largest), then evaluation never allocates.
struct DecisionScratch {
  Eigen::VectorXd z;       // standardised inputs
  Eigen::VectorXd kernel;  // kernel values against the support vectors
  Eigen::VectorXd dec;     // decision values
  Eigen::VectorXi votes;   // one-vs-one votes

  void reserve(const TransitionClassifier& c);
};

// Decision values of a trained classifier at x_full (the whole feature vector, size >= every
// index in c.features). Writes num_decision_values(c) values to scratch.dec(0..):
// svm: the nr_class*(nr_class-1)/2 one-vs-one values in libsvm's order; sparse_lr: nr_w values;
// progress: the predicted progress of each successor row (nr_class - 1 values).
// Returns the number written (0 for terminal and constant). Requires a reserved scratch.
int decision_values(const TransitionClassifier& c, const double* x_full, DecisionScratch& scratch) noexcept;
int num_decision_values(const TransitionClassifier& c) noexcept;

// The class label the classifier picks at x_full (kStay, or successor k >= 1), with the same
// tie-breaking as libsvm's and liblinear's predict. terminal -> kStay; constant -> its class.
int decide(const TransitionClassifier& c, const double* x_full, DecisionScratch& scratch) noexcept;

}  // namespace seqsync
