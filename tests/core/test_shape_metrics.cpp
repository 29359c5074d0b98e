#include "camruler/core/shape_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camruler {

TEST(ShapeMetrics, AxisAlignedRectangle) {
  const ShapeMetrics m = compute_shape_metrics({{10, 20}, {40, 20}, {40, 60}, {10, 60}});
  EXPECT_NEAR(m.length_mm, 40.0, 1e-4);
  EXPECT_NEAR(m.width_mm, 30.0, 1e-4);
  EXPECT_DOUBLE_EQ(m.extent_x_mm, 30.0);
  EXPECT_DOUBLE_EQ(m.extent_y_mm, 40.0);
  EXPECT_DOUBLE_EQ(m.diagonal_mm, 50.0);  // Eq. 1: sqrt(30^2 + 40^2)
  EXPECT_DOUBLE_EQ(m.area_mm2, 1200.0);
  EXPECT_NEAR(m.max_feret_mm, 50.0, 1e-4);
  EXPECT_NEAR(m.centroid_mm.x, 25.0, 1e-12);
  EXPECT_NEAR(m.centroid_mm.y, 40.0, 1e-12);
  EXPECT_NEAR(m.angle_deg, 90.0, 1e-3);
}

TEST(ShapeMetrics, RotatedRectangleKeepsMinAreaSides) {
  const double a = 30.0 * CV_PI / 180.0;
  std::vector<cv::Point2d> pts;
  for (auto [x, y] : {std::pair{-25.0, -10.0}, {25.0, -10.0}, {25.0, 10.0}, {-25.0, 10.0}})
    pts.emplace_back(100 + x * std::cos(a) - y * std::sin(a), 50 + x * std::sin(a) + y * std::cos(a));
  const ShapeMetrics m = compute_shape_metrics(pts);
  EXPECT_NEAR(m.length_mm, 50.0, 1e-4);
  EXPECT_NEAR(m.width_mm, 20.0, 1e-4);
  EXPECT_NEAR(m.angle_deg, 30.0, 1e-3);
  EXPECT_NEAR(m.area_mm2, 1000.0, 1e-9);
  EXPECT_GT(m.extent_x_mm, 20.0);
}

TEST(ShapeMetrics, DiagonalIsEquationOne) { EXPECT_DOUBLE_EQ(box_diagonal(3.0, 4.0), 5.0); }

}  // namespace camruler
