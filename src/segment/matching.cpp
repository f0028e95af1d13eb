// The Hungarian algorithm (shortest augmenting paths with row/column potentials) and brute force.
#include "seqsync/segment/matching.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace seqsync {

std::vector<int> hungarian_assignment(const Eigen::MatrixXd& weight) {
  const auto R = static_cast<int>(weight.rows());
  const auto C = static_cast<int>(weight.cols());
  const int n = std::max(R, C);
  std::vector<int> match(static_cast<size_t>(R), -1);
  if (R == 0 || C == 0) return match;
  // Square cost matrix: maximising weight is minimising -weight; padding rows or columns cost 0
  // (every real row of the shorter side is matched whatever the padding costs).
  Eigen::MatrixXd cost = Eigen::MatrixXd::Zero(n, n);
  cost.topLeftCorner(R, C) = -weight;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // 1-based potentials u (rows), v (columns); p[j]: row matched to column j (0 = none).
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0);
  std::vector<int> p(n + 1, 0), way(n + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(n + 1, kInf);
    std::vector<bool> used(n + 1, false);
    do {
      used[j0] = true;
      const int i0 = p[j0];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double cur = cost(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= n; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {  // augment along the path
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  for (int j = 1; j <= n; ++j)
    if (p[j] >= 1 && p[j] <= R && j <= C) match[static_cast<size_t>(p[j] - 1)] = j - 1;
  return match;
}

std::vector<int> brute_force_assignment(const Eigen::MatrixXd& weight) {
  const auto R = static_cast<int>(weight.rows());
  const auto C = static_cast<int>(weight.cols());
  if (std::max(R, C) > kBruteForceMaxSize)
    throw std::invalid_argument("brute_force_assignment: at most " + std::to_string(kBruteForceMaxSize) + " per side");
  const int n = std::max(R, C);
  // Every permutation of the padded square problem; row r takes column perm[r] (if real).
  std::vector<int> perm(static_cast<size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  std::vector<int> best(static_cast<size_t>(R), -1);
  double best_weight = -std::numeric_limits<double>::infinity();
  do {
    double w = 0.0;
    for (int r = 0; r < R; ++r)
      if (perm[static_cast<size_t>(r)] < C) w += weight(r, perm[static_cast<size_t>(r)]);
    if (w > best_weight) {
      best_weight = w;
      for (int r = 0; r < R; ++r)
        best[static_cast<size_t>(r)] = perm[static_cast<size_t>(r)] < C ? perm[static_cast<size_t>(r)] : -1;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

double assignment_weight(const Eigen::MatrixXd& weight, const std::vector<int>& match) {
  double w = 0.0;
  for (size_t r = 0; r < match.size(); ++r)
    if (match[r] >= 0) w += weight(static_cast<Eigen::Index>(r), match[r]);
  return w;
}

}  // namespace seqsync
