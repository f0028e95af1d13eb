// The Hungarian algorithm cross-checked against exhaustive search on seeded random problems.
#include "seqsync/segment/matching.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <stdexcept>

namespace seqsync {
namespace {

void expect_valid(const std::vector<int>& match, Eigen::Index rows, Eigen::Index cols) {
  ASSERT_EQ(static_cast<Eigen::Index>(match.size()), rows);
  std::set<int> used;
  int matched = 0;
  for (int c : match) {
    if (c < 0) continue;
    EXPECT_LT(c, cols);
    EXPECT_TRUE(used.insert(c).second) << "column " << c << " matched twice";
    ++matched;
  }
  EXPECT_EQ(matched, std::min(rows, cols));
}

TEST(Matching, HandExample) {
  // Rows want the diagonal except that row 0 and row 1 both prefer column 0.
  Eigen::MatrixXd w(3, 3);
  w << 10, 9, 0,  //
      10, 1, 0,   //
      0, 0, 5;
  const auto match = hungarian_assignment(w);
  EXPECT_EQ(match, (std::vector<int>{1, 0, 2}));  // 9 + 10 + 5 = 24 beats 10 + 1 + 5
  EXPECT_DOUBLE_EQ(assignment_weight(w, match), 24.0);
}

TEST(Matching, HungarianEqualsBruteForceOnRandomProblems) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> size(1, 6);
  std::uniform_int_distribution<int> value(-20, 40);  // integers: ties happen, weights compare exactly
  for (int trial = 0; trial < 300; ++trial) {
    const int R = size(rng), C = size(rng);
    Eigen::MatrixXd w(R, C);
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) w(r, c) = value(rng);
    const auto h = hungarian_assignment(w);
    const auto b = brute_force_assignment(w);
    expect_valid(h, R, C);
    expect_valid(b, R, C);
    EXPECT_DOUBLE_EQ(assignment_weight(w, h), assignment_weight(w, b)) << "trial " << trial << "\n" << w;
  }
}

TEST(Matching, EmptyAndOversized) {
  EXPECT_TRUE(hungarian_assignment(Eigen::MatrixXd(0, 3)).empty());
  EXPECT_EQ(hungarian_assignment(Eigen::MatrixXd(2, 0)), (std::vector<int>{-1, -1}));
  EXPECT_THROW(brute_force_assignment(Eigen::MatrixXd::Zero(kBruteForceMaxSize + 1, 2)), std::invalid_argument);
}

}  // namespace
}  // namespace seqsync
