// The classifier's switch margin through its row of the classifier table (classifier_registry.hpp).
#include "seqsync/learn/switch_score.hpp"

#include <cmath>
#include <limits>

#include "seqsync/learn/classifier_registry.hpp"

namespace seqsync {

double switch_margin(const TransitionClassifier& c, const double* x_full, DecisionScratch& scratch) noexcept {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (c.kind == ClassifierKind::terminal) return -inf;
  if (c.kind == ClassifierKind::constant) return c.constant_class != kStay ? inf : -inf;
  const ClassifierRow* row = classifier_row(c.kind);
  if (row == nullptr) return -inf;
  decision_values(c, x_full, scratch);
  return row->switch_margin(c, scratch);
}

double switch_score(const TransitionClassifier& c, const double* x_full, DecisionScratch& scratch) noexcept {
  const double m = switch_margin(c, x_full, scratch);
  return 1.0 / (1.0 + std::exp(-m));  // 0 at -infinity, 1 at +infinity
}

}  // namespace seqsync
