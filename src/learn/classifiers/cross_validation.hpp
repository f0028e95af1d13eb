// Helpers every classifier row shares: seed streams, cross-validation counting and grid order.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "seqsync/data/random.hpp"
#include "seqsync/learn/classifier_registry.hpp"

namespace seqsync::classifier_detail {

// The named seed streams derived from a classifier's seed (derive_seed(seed, stream, a, b)).
inline constexpr std::uint64_t kFoldStream = 1;    // the stratified fold split
inline constexpr std::uint64_t kLinearStream = 2;  // liblinear's srand, per (grid point, fold)

// The one class held by the samples `idx`, or -1 if they hold several (or none).
inline int single_class(const std::vector<int>& idx, const std::vector<int>& y) {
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
int count_cv_correct(const TrainingSet& set, const std::vector<int>& fold, int folds, FitPredict&& fit_predict) {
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

inline std::vector<int> all_indices(int m) {
  std::vector<int> idx(m);
  for (int i = 0; i < m; ++i) idx[i] = i;
  return idx;
}

inline std::vector<double> sorted_copy(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// Index of the first maximum of v[0..n).
template <class Vector>
int first_argmax(const Vector& v, int n) noexcept {
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (v[i] > v[best]) best = i;
  }
  return best;
}

// Reads an n-vector / rows x cols matrix field (one array per row), naming the field on error.
double read_number(const JsonField& f);                        // finite
Eigen::VectorXd read_vector(const JsonField& f, long long n);  // n < 0: any length
Eigen::MatrixXd read_matrix(const JsonField& f, long long rows, long long cols);
int read_int(const JsonField& f, long long lo, long long hi);  // an integer in [lo, hi]
std::vector<int> read_ints(const JsonField& f, long long lo, long long hi);
nlohmann::json vector_json(const Eigen::VectorXd& v);
nlohmann::json matrix_json(const Eigen::MatrixXd& m);

}  // namespace seqsync::classifier_detail
