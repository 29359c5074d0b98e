#include "camruler/track/linear_assignment.h"

#include <algorithm>
#include <limits>

namespace camruler::track {

namespace {

// rows <= cols. Shortest augmenting paths from each row in turn, Dijkstra over columns with
// reduced costs c(i, j) - u(i) - v(j) >= 0 (the potentials keep them non-negative).
std::vector<int> solve_wide(const CostMatrix& c) {
  const int n = c.rows, m = c.cols;
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based internally: column 0 is the virtual start of each augmenting path.
  std::vector<double> u(n + 1, 0), v(m + 1, 0), minv(m + 1);
  std::vector<int> row_of_col(m + 1, 0), way(m + 1, 0);
  std::vector<char> used(m + 1);
  for (int i = 1; i <= n; ++i) {
    row_of_col[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const int i0 = row_of_col[j0];
      double delta = inf;
      int j1 = 0;
      const double* row = &c.values[size_t(i0 - 1) * m];
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = row[j - 1] - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[row_of_col[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of_col[j0] != 0);
    do {  // flip the path
      const int j1 = way[j0];
      row_of_col[j0] = row_of_col[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> col_of_row(n, -1);
  for (int j = 1; j <= m; ++j)
    if (row_of_col[j] > 0) col_of_row[row_of_col[j] - 1] = j - 1;
  return col_of_row;
}

}  // namespace

std::vector<int> solve_assignment(const CostMatrix& cost) {
  if (cost.rows == 0 || cost.cols == 0) return std::vector<int>(cost.rows, -1);
  if (cost.rows <= cost.cols) return solve_wide(cost);
  CostMatrix t(cost.cols, cost.rows);
  for (int r = 0; r < cost.rows; ++r)
    for (int c = 0; c < cost.cols; ++c) t(c, r) = cost(r, c);
  const std::vector<int> row_of_col = solve_wide(t);
  std::vector<int> col_of_row(cost.rows, -1);
  for (int c = 0; c < cost.cols; ++c)
    if (row_of_col[c] >= 0) col_of_row[row_of_col[c]] = c;
  return col_of_row;
}

AssignmentResult linear_assignment(const CostMatrix& cost, double thresh) {
  AssignmentResult result;
  if (cost.rows == 0 || cost.cols == 0) {
    for (int r = 0; r < cost.rows; ++r) result.unmatched_rows.push_back(r);
    for (int c = 0; c < cost.cols; ++c) result.unmatched_cols.push_back(c);
    return result;
  }
  // cost - thresh where admissible (< 0 gains), 0 where not: an inadmissible "match" gains
  // nothing over no match, so the optimum of the full assignment restricted to negative
  // entries is the gated optimum.
  CostMatrix gain(cost.rows, cost.cols, 0.0);
  for (size_t k = 0; k < cost.values.size(); ++k) {
    const double c = cost.values[k];
    if (c <= thresh) gain.values[k] = std::min(c - thresh, -1e-12);
  }
  const std::vector<int> col_of_row = solve_assignment(gain);
  std::vector<char> col_used(cost.cols, 0);
  for (int r = 0; r < cost.rows; ++r) {
    const int c = col_of_row[r];
    if (c >= 0 && cost(r, c) <= thresh) {
      result.matches.emplace_back(r, c);
      col_used[c] = 1;
    } else {
      result.unmatched_rows.push_back(r);
    }
  }
  for (int c = 0; c < cost.cols; ++c)
    if (!col_used[c]) result.unmatched_cols.push_back(c);
  return result;
}

}  // namespace camruler::track
