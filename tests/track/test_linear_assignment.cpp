#include "camruler/track/linear_assignment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <numeric>
#include <random>

namespace camruler::track {
namespace {

double total(const CostMatrix& c, const std::vector<int>& col_of_row) {
  double s = 0;
  for (int r = 0; r < c.rows; ++r)
    if (col_of_row[r] >= 0) s += c(r, col_of_row[r]);
  return s;
}

// Minimum over all injective assignments of min(rows, cols) pairs.
double brute_force_full(const CostMatrix& c) {
  const bool wide = c.rows <= c.cols;
  const int n = wide ? c.rows : c.cols, m = wide ? c.cols : c.rows;
  std::vector<int> perm(m);
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {  // the first n entries of every permutation of m: all injections (with repeats)
    double s = 0;
    for (int i = 0; i < n; ++i) s += wide ? c(i, perm[i]) : c(perm[i], i);
    best = std::min(best, s);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

// Minimum of sum(cost - thresh) over all partial matchings using pairs with cost <= thresh.
double brute_force_gated(const CostMatrix& c, double thresh) {
  double best = 0;
  std::vector<char> used(c.cols, 0);
  std::function<void(int, double)> go = [&](int r, double s) {
    if (r == c.rows) {
      best = std::min(best, s);
      return;
    }
    go(r + 1, s);  // row r unmatched
    for (int j = 0; j < c.cols; ++j) {
      if (used[j] || c(r, j) > thresh) continue;
      used[j] = 1;
      go(r + 1, s + c(r, j) - thresh);
      used[j] = 0;
    }
  };
  go(0, 0);
  return best;
}

CostMatrix random_matrix(std::mt19937& rng, int rows, int cols, bool integer) {
  CostMatrix c(rows, cols);
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> k(0, 4);  // many ties
  for (double& v : c.values) v = integer ? k(rng) : u(rng);
  return c;
}

TEST(LinearAssignment, FullAssignmentMatchesBruteForce) {
  std::mt19937 rng(20240601);
  std::uniform_int_distribution<int> size(1, 6);
  for (int trial = 0; trial < 600; ++trial) {
    const int rows = size(rng), cols = size(rng);
    const CostMatrix c = random_matrix(rng, rows, cols, trial % 2 == 0);
    const std::vector<int> a = solve_assignment(c);
    ASSERT_EQ(int(a.size()), rows);
    std::vector<int> seen;
    for (int col : a) {
      if (col < 0) continue;
      ASSERT_LT(col, cols);
      seen.push_back(col);
    }
    std::sort(seen.begin(), seen.end());
    ASSERT_TRUE(std::adjacent_find(seen.begin(), seen.end()) == seen.end()) << "column twice";
    ASSERT_EQ(int(seen.size()), std::min(rows, cols));
    EXPECT_NEAR(total(c, a), brute_force_full(c), 1e-9)
        << "trial " << trial << " (" << rows << "x" << cols << ")";
  }
}

TEST(LinearAssignment, GatedAssignmentMatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> size(0, 5);
  std::uniform_real_distribution<double> th(0.1, 0.9);
  for (int trial = 0; trial < 600; ++trial) {
    const int rows = size(rng), cols = size(rng);
    const CostMatrix c = random_matrix(rng, rows, cols, false);
    const double thresh = th(rng);
    const AssignmentResult r = linear_assignment(c, thresh);
    double s = 0;
    std::vector<char> row_seen(rows, 0), col_seen(cols, 0);
    for (auto [i, j] : r.matches) {
      ASSERT_LE(c(i, j), thresh);
      ASSERT_FALSE(row_seen[i]++);
      ASSERT_FALSE(col_seen[j]++);
      s += c(i, j) - thresh;
    }
    for (int i : r.unmatched_rows) ASSERT_FALSE(row_seen[i]++);
    for (int j : r.unmatched_cols) ASSERT_FALSE(col_seen[j]++);
    EXPECT_EQ(int(r.matches.size() + r.unmatched_rows.size()), rows);
    EXPECT_EQ(int(r.matches.size() + r.unmatched_cols.size()), cols);
    EXPECT_NEAR(s, brute_force_gated(c, thresh), 1e-9) << "trial " << trial;
  }
}

TEST(LinearAssignment, EmptyAndInadmissible) {
  EXPECT_TRUE(solve_assignment(CostMatrix(0, 3)).empty());
  const AssignmentResult none = linear_assignment(CostMatrix(2, 3, 0.95), 0.8);
  EXPECT_TRUE(none.matches.empty());
  EXPECT_EQ(none.unmatched_rows, (std::vector<int>{0, 1}));
  EXPECT_EQ(none.unmatched_cols, (std::vector<int>{0, 1, 2}));
  // Greedy would take (0,0) = 0.1 and leave row 1 unmatched; the optimum takes both.
  CostMatrix c(2, 2, 1.0);
  c(0, 0) = 0.1, c(0, 1) = 0.2, c(1, 0) = 0.3;
  const AssignmentResult r = linear_assignment(c, 0.8);
  EXPECT_EQ(r.matches, (std::vector<std::pair<int, int>>{{0, 1}, {1, 0}}));
}

}  // namespace
}  // namespace camruler::track
