// Optimal one-to-one matching of two sets (the assignment problem), used to pair learned MP names
// (`<flow>_mp<k>`) with reference names before scoring: the Hungarian algorithm, and an
// exhaustive search for small sets that cross-checks it.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace seqsync {

// weight: R x C, any finite values. Returns match (R entries): match[r] is the column matched to
// row r, or -1 when R > C leaves r unmatched; min(R, C) pairs that maximise the summed weight.
// O(max(R, C)^3).
std::vector<int> hungarian_assignment(const Eigen::MatrixXd& weight);

// The same by trying every matching; max(R, C) must be at most kBruteForceMaxSize (at most 9! =
// 362880 matchings). Throws std::invalid_argument beyond.
inline constexpr int kBruteForceMaxSize = 9;
std::vector<int> brute_force_assignment(const Eigen::MatrixXd& weight);

// Summed weight of a matching.
double assignment_weight(const Eigen::MatrixXd& weight, const std::vector<int>& match);

}  // namespace seqsync
