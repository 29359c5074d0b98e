#include "camruler/plane/edge_shift.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace camruler::plane {
namespace {

std::vector<cv::Point2d> segment(cv::Point2d a, cv::Point2d b, int steps) {
  std::vector<cv::Point2d> out;
  for (int k = 0; k <= steps; ++k) out.push_back(a + (b - a) * (double(k) / steps));
  return out;
}

void append(std::vector<cv::Point2d>& to, const std::vector<cv::Point2d>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

// One visible side: E_u is the top edge y = 0, x = 0..100; the side is a parallelogram whose
// lower edge is E_u shifted by (10, 30); E_l also holds the silhouette's two slanted edges.
struct OneSide {
  std::vector<cv::Point2d> upper = segment({0, 0}, {100, 0}, 100);
  std::vector<cv::Point2d> lower;
  OneSide() {
    append(lower, segment({10, 30}, {110, 30}, 100));
    append(lower, segment({0, 0}, {10, 30}, 30));
    append(lower, segment({100, 0}, {110, 30}, 30));
  }
};

TEST(Algorithm1, LargestSmallestDistanceOnOneSide) {
  const OneSide s;
  const auto shift = largest_min_distance_shift(s.upper, s.lower);
  ASSERT_TRUE(shift);
  // Interior points are 30 from the lower edge; near x = 0 the left slanted edge is closer
  // (distance 30 x / sqrt(1000)), so the first point at 30 is x = 32 (the first of the ties).
  EXPECT_EQ(shift->start, cv::Point2d(32, 0));
  EXPECT_EQ(shift->end, cv::Point2d(32, 30));
  EXPECT_DOUBLE_EQ(shift->cost, 30);
}

TEST(Algorithm1, EveryUpperPointSearchesAllOfTheLowerEdge) {
  // The paper's never-reset inner index would give the second point no candidates; the nearest
  // lower point of (100, 0) is listed first, that of (0, 0) last.
  const std::vector<cv::Point2d> upper = {{100, 0}, {0, 0}};
  const std::vector<cv::Point2d> lower = {{100, 10}, {0, 40}};
  const auto shift = largest_min_distance_shift(upper, lower);
  ASSERT_TRUE(shift);
  EXPECT_EQ(shift->start_index, 1u);
  EXPECT_EQ(shift->end_index, 1u);
  EXPECT_DOUBLE_EQ(shift->cost, 40);
}

TEST(Algorithm1, IndependentOfTheOrderOfTheLowerEdge) {
  OneSide s;
  std::mt19937 rng(5);
  std::shuffle(s.lower.begin(), s.lower.end(), rng);
  const auto shift = largest_min_distance_shift(s.upper, s.lower);
  ASSERT_TRUE(shift);
  EXPECT_EQ(shift->start, cv::Point2d(32, 0));
  EXPECT_EQ(shift->end, cv::Point2d(32, 30));
}

TEST(Algorithm1, EmptyEdgesHaveNoShift) {
  EXPECT_FALSE(largest_min_distance_shift({}, {{1, 1}}));
  EXPECT_FALSE(largest_min_distance_shift({{1, 1}}, {}));
}

TEST(Algorithm2, RecoversTheSideShiftOnOneSide) {
  const OneSide s;
  const auto initial = largest_min_distance_shift(s.upper, s.lower);
  ASSERT_TRUE(initial);
  const auto refined = refine_shift(s.upper, s.lower, *initial, 60);
  ASSERT_TRUE(refined);
  EXPECT_EQ(refined->start, initial->start);
  EXPECT_EQ(refined->vector(), cv::Point2d(10, 30));
  EXPECT_DOUBLE_EQ(refined->cost, 0);
}

TEST(Algorithm2, KOfOneKeepsTheInitialVector) {
  const OneSide s;
  const auto initial = largest_min_distance_shift(s.upper, s.lower);
  const auto refined = refine_shift(s.upper, s.lower, *initial, 1);
  ASSERT_TRUE(refined);
  EXPECT_EQ(refined->vector(), cv::Point2d(0, 30));
  EXPECT_GT(refined->cost, 0);
}

TEST(Algorithm2, RecoversTheShiftOfATwoSidedBox) {
  // Two visible sides: E_u is a V from (0,0) down to the near corner (50,20) and up to (100,0);
  // the box is 25 px tall in the image, straight down: E_l = E_u + (0, 25) and two vertical edges.
  std::vector<cv::Point2d> upper = segment({0, 0}, {50, 20}, 50);
  append(upper, segment({50, 20}, {100, 0}, 50));
  std::vector<cv::Point2d> lower;
  for (const cv::Point2d& p : upper) lower.push_back(p + cv::Point2d(0, 25));
  append(lower, segment({0, 0}, {0, 25}, 25));
  append(lower, segment({100, 0}, {100, 25}, 25));
  const auto initial = largest_min_distance_shift(upper, lower);
  ASSERT_TRUE(initial);
  EXPECT_LT(initial->cost, 25.0 + 1e-9);  // the perpendicular distance is at most the height
  const auto refined = refine_shift(upper, lower, *initial, 80);
  ASSERT_TRUE(refined);
  EXPECT_NEAR(refined->vector().x, 0, 1e-9);
  EXPECT_NEAR(refined->vector().y, 25, 1e-9);
}

TEST(SummedNearestDistance, ExactOnAHandMadeSet) {
  const std::vector<cv::Point2d> targets = {{0, 0}, {10, 0}};
  const std::vector<cv::Point2d> points = {{0, 3}, {10, 4}, {5, 0}};
  EXPECT_DOUBLE_EQ(summed_nearest_distance(points, {0, 0}, targets), 3 + 4 + 5);
  EXPECT_DOUBLE_EQ(summed_nearest_distance(points, {0, -3}, targets), 0 + 1 + std::hypot(5, 3));
}

TEST(SummedNearestDistance, FarQueriesFindTheirNearestPoint) {
  std::vector<cv::Point2d> targets;
  for (int k = 0; k < 500; ++k) targets.emplace_back(k % 50, k / 50);
  const double d = summed_nearest_distance({{-100, 5}}, {0, 0}, targets);
  EXPECT_DOUBLE_EQ(d, 100);
}

// Whole-pixel edges (as masks give them) are scored from a distance map; the same edges moved by
// half a pixel take the exact index. Both must pick the same end at the same cost.
TEST(RefineShift, WholePixelEdgesAgreeWithTheExactIndex) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> jitter(-1, 1);
  std::vector<cv::Point2d> upper, lower;
  for (int x = 0; x <= 120; ++x) upper.emplace_back(x, std::round(0.3 * x) + jitter(rng));
  for (int x = -8; x <= 112; ++x) lower.emplace_back(x, std::round(0.35 * x) + 70 + jitter(rng));
  for (int y = 0; y <= 70; ++y) lower.emplace_back(std::round(128 + 0.1 * y), 36 + y);
  std::vector<cv::Point2d> upper_half = upper, lower_half = lower;
  for (auto& p : upper_half) p += cv::Point2d(0.5, 0.5);
  for (auto& p : lower_half) p += cv::Point2d(0.5, 0.5);
  const auto initial = largest_min_distance_shift(upper, lower);
  const auto initial_half = largest_min_distance_shift(upper_half, lower_half);
  ASSERT_TRUE(initial && initial_half);
  ASSERT_EQ(initial->end_index, initial_half->end_index);
  const auto fast = refine_shift(upper, lower, *initial, 0);
  const auto exact = refine_shift(upper_half, lower_half, *initial_half, 0);
  ASSERT_TRUE(fast && exact);
  EXPECT_EQ(fast->end_index, exact->end_index);
  EXPECT_NEAR(fast->cost, exact->cost, 1e-3 * exact->cost);
  EXPECT_NEAR(fast->cost, summed_nearest_distance(upper, fast->vector(), lower), 1e-3 * fast->cost);
}

}  // namespace
}  // namespace camruler::plane
