#include "camruler/measure/disc_rim_circle.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camruler::measure {
namespace {

// A circle of radius 100 px around (300, 200), `n` points; the points within `bulge_deg` of
// straight down pushed outward by up to `bulge_px` (a shadow joining the outline on one side).
std::vector<cv::Point2d> egg(int n, double bulge_deg, double bulge_px) {
  std::vector<cv::Point2d> outline;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * CV_PI * k / n;
    const double from_down = std::abs(std::remainder(a - CV_PI / 2, 2 * CV_PI)) * 180 / CV_PI;
    const double push =
        from_down < bulge_deg ? bulge_px * std::cos(from_down / bulge_deg * CV_PI / 2) : 0;
    outline.push_back(cv::Point2d(300, 200) + (100 + push) * cv::Point2d(std::cos(a), std::sin(a)));
  }
  return outline;
}

TEST(FitRimCircle, AnExactCircleIsItself) {
  const auto rim = fit_rim_circle(egg(720, 0, 0));
  ASSERT_TRUE(rim);
  EXPECT_NEAR(rim->radius, 100, 1e-6);
  EXPECT_NEAR(rim->center.x, 300, 1e-6);
  EXPECT_NEAR(rim->center.y, 200, 1e-6);
  EXPECT_DOUBLE_EQ(rim->inlier_fraction, 1.0);
}

// A shadow over a third of the outline stretches it by 12 px: the rim circle ignores it, where a
// least-squares ellipse's major axis is 6 % too long.
TEST(FitRimCircle, AOneSidedShadowIsLeftOut) {
  const auto rim = fit_rim_circle(egg(720, 60, 12));
  ASSERT_TRUE(rim);
  EXPECT_NEAR(rim->radius, 100, 0.5);
  EXPECT_NEAR(rim->center.y, 200, 0.5);
  for (const auto& p : rim->inliers) EXPECT_LT(cv::norm(p - cv::Point2d(300, 200)), 102);
  EXPECT_NEAR(rim->inlier_fraction, 2.0 / 3, 0.05);
}

TEST(FitRimCircle, TooFewPointsOrNoCircleGiveNothing) {
  EXPECT_FALSE(fit_rim_circle(egg(8, 0, 0)));
  std::vector<cv::Point2d> square;
  for (int k = 0; k < 400; ++k) {
    const double t = (k % 100) / 100.0;
    const cv::Point2d corners[] = {{0, 0}, {200, 0}, {200, 200}, {0, 200}, {0, 0}};
    square.push_back(corners[k / 100] + t * (corners[k / 100 + 1] - corners[k / 100]));
  }
  EXPECT_FALSE(fit_rim_circle(square));
}

}  // namespace
}  // namespace camruler::measure
