// How strongly a node's transition classifier wants to switch, as a number over time rather than
// the decision alone (the report's classifier confidence; off the real-time path, though it
// allocates nothing either).
#pragma once

#include "seqsync/learn/decision.hpp"

namespace seqsync {

// The margin of the best switch over staying at x_full (the whole feature vector): > 0 where
// decide() switches and < 0 where it stays (for two classes exactly; exactly 0 is either). svm:
// the largest one-vs-one decision value of a successor against the stay class; sparse_lr: the
// log-odds of switching (two classes), else the best successor's value over the stay class's;
// progress: the predicted progress beyond its threshold of the successor closest to it.
// terminal: -infinity; constant: +infinity when its class switches, else -infinity. Requires a
// scratch reserved for c.
double switch_margin(const TransitionClassifier& c, const double* x_full, DecisionScratch& scratch) noexcept;

// The logistic of switch_margin, in [0, 1], 0.5 on the decision boundary: the probability of
// switching for a two-class sparse_lr (liblinear's predict_probability), a monotone score for the
// others (libsvm models carry no probability estimates).
double switch_score(const TransitionClassifier& c, const double* x_full, DecisionScratch& scratch) noexcept;

}  // namespace seqsync
