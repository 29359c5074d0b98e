// The distance field of a silhouette and the convex-polygon distance read what
// cv::pointPolygonTest computes from the whole outline, to a small fraction of a pixel near it.
#include "camruler/solid/silhouette_distance.h"
#include "camruler/solid/convex_silhouette.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>

namespace camruler::solid {
namespace {

// A concave, slanted outline with sub-pixel vertices (an L with a notch).
std::vector<cv::Point2f> l_shape() {
  return {{100.3f, 80.6f},  {240.2f, 95.1f},  {232.7f, 160.4f}, {170.9f, 154.2f},
          {160.1f, 250.8f}, {150.2f, 200.3f}, {140.4f, 251.7f}, {92.6f, 243.9f}};
}

TEST(SilhouetteDistance, MatchesTheOutlineNearIt) {
  const std::vector<cv::Point2f> outline = l_shape();
  const SilhouetteDistance field(outline, 30);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> x(63, 270), y(51, 281);  // on the grid
  int near = 0;
  for (int k = 0; k < 4000; ++k) {
    const cv::Point2f p(x(rng), y(rng));
    const double exact = cv::pointPolygonTest(outline, p, true);
    const double read = field.at(p);
    if (std::abs(exact) < 4) {
      ++near;
      EXPECT_NEAR(read, exact, 1e-3) << p;
    } else {
      // Far off, the filled outline's transform: within a pixel or two (more near a thin notch,
      // whose tip no pixel centre reaches).
      EXPECT_NEAR(read, exact, 2.5) << p;
      EXPECT_EQ(read > 0, exact > 0) << p;
    }
  }
  EXPECT_GT(near, 100);
}

TEST(SilhouetteDistance, GrowsBeyondItsGrid) {
  const std::vector<cv::Point2f> outline = l_shape();
  const SilhouetteDistance field(outline, 10);
  const cv::Point2f far_off(600, 170);
  EXPECT_NEAR(field.at(far_off), cv::pointPolygonTest(outline, far_off, true), 12);
  EXPECT_LT(field.at(far_off), field.at({400, 170}));
}

TEST(SilhouetteDistance, CoarseCellsStayExactOnStraightSides) {
  const std::vector<cv::Point2f> square = {{0, 0}, {1000, 0}, {1000, 1000}, {0, 1000}};
  const SilhouetteDistance field(square, 50, 1 << 12);  // cells of about 17 px
  EXPECT_NEAR(field.at({500.4f, 1.3f}), 1.3, 0.05);
  EXPECT_NEAR(field.at({998.1f, 400.2f}), 1.9, 0.05);
  EXPECT_NEAR(field.at({300.7f, 1002.6f}), -2.6, 0.05);
}

TEST(ConvexDistance, AgreesWithPointPolygonTest) {
  std::vector<cv::Point2f> points = l_shape(), hull;
  cv::convexHull(points, hull);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> x(50, 290), y(40, 300);
  for (int k = 0; k < 2000; ++k) {
    const cv::Point2f p(x(rng), y(rng));
    EXPECT_NEAR(signed_distance_to_convex(hull, p), cv::pointPolygonTest(hull, p, true), 1e-3);
  }
  std::reverse(hull.begin(), hull.end());  // either orientation
  EXPECT_NEAR(signed_distance_to_convex(hull, {150, 150}),
              cv::pointPolygonTest(hull, cv::Point2f(150, 150), true), 1e-3);
}

}  // namespace
}  // namespace camruler::solid
