// Linear assignment: the minimum-cost matching of rows (tracks) to columns (detections).
//
// solve_assignment() is the shortest-augmenting-path algorithm with dual potentials (the core of
// Jonker-Volgenant 1987 and of the Hungarian method in its O(n^2 m) form), for rectangular
// matrices: every row is assigned when rows <= cols, every column when cols < rows.
//
// linear_assignment() is the gated form ByteTrack uses (lap.lapjv(cost, extend_cost=True,
// cost_limit=thresh) in Ultralytics' matching.py): pairs with cost > thresh are never matched,
// and the matching minimizes sum(cost - thresh) over the matched pairs, i.e. each extra match
// must pay for itself against leaving both sides unmatched.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace camruler::track {

// A dense rows x cols cost matrix, row-major.
struct CostMatrix {
  int rows = 0, cols = 0;
  std::vector<double> values;
  CostMatrix() = default;
  CostMatrix(int r, int c, double fill = 0) : rows(r), cols(c), values(std::size_t(r) * c, fill) {}
  double& operator()(int r, int c) { return values[std::size_t(r) * cols + c]; }
  double operator()(int r, int c) const { return values[std::size_t(r) * cols + c]; }
};

// For each row, its column (-1 where unassigned because cols < rows). Minimizes the total cost.
// Costs must be finite.
std::vector<int> solve_assignment(const CostMatrix& cost);

struct AssignmentResult {
  std::vector<std::pair<int, int>> matches;  // (row, col), ordered by row
  std::vector<int> unmatched_rows;
  std::vector<int> unmatched_cols;
};

AssignmentResult linear_assignment(const CostMatrix& cost, double thresh);

}  // namespace camruler::track
