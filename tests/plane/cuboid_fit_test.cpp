#include "camruler/plane/cuboid_fit.h"
#include "camruler/synth/workplane_scene.h"
#include "exact_calibration.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace camruler::plane {
namespace {

// The silhouette as a rasterised mask's contour (what the pipeline gives the fit), and the
// top face's edges that lie inside the silhouette (E_u).
void exact_silhouette(const PlaneCalibration& cal, const Cuboid& truth,
                      std::vector<cv::Point>& contour, std::vector<cv::Point2d>& upper) {
  const std::vector<cv::Point2f> hull = project_cuboid_hull(cal, truth);
  ASSERT_FALSE(hull.empty());
  const int shift = 4;  // fillPoly's fixed-point bits: sub-pixel vertices
  std::vector<cv::Point> fixed;
  for (const cv::Point2f& p : hull)
    fixed.emplace_back(int(std::lround(p.x * (1 << shift))), int(std::lround(p.y * (1 << shift))));
  cv::Mat mask = cv::Mat::zeros(cal.image_size, CV_8U);
  cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{fixed}, cv::Scalar(255), cv::LINE_8,
               shift);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  ASSERT_EQ(contours.size(), 1u);
  contour = contours[0];
  const auto corners = cuboid_corners(truth);
  std::vector<cv::Point2d> top;
  for (size_t k = 4; k < 8; ++k) top.push_back(*pixel_from_plane(cal, corners[k]));
  for (int e = 0; e < 4; ++e)
    for (int s = 1; s < 40; ++s) {
      const cv::Point2d p =
          top[size_t(e)] + (top[size_t((e + 1) % 4)] - top[size_t(e)]) * (s / 40.0);
      if (cv::pointPolygonTest(hull, cv::Point2f(p), true) > 1.5) upper.push_back(p);
    }
}

TEST(CuboidFit, RecoversABoxFromItsExactSilhouette) {
  for (double tilt_deg : {20.0, 35.0}) {
    SCOPED_TRACE(tilt_deg);
    const double tilt = tilt_deg * CV_PI / 180;
    const cv::Point3d target(150, 110, 0);
    const synth::WorkplaneCamera cam = synth::look_at_board(
        target + cv::Point3d(0.3 * std::sin(tilt), -std::sin(tilt), std::cos(tilt)) * 480, target,
        0.1, 1500, 1600, 1200);
    const PlaneCalibration cal = calibration_of(cam);
    Cuboid truth;
    truth.center_in_plane = {140, 120};
    truth.yaw_rad = 0.4;
    truth.length_mm = 62, truth.width_mm = 38, truth.height_mm = 45;
    std::vector<cv::Point> contour;
    std::vector<cv::Point2d> upper;
    exact_silhouette(cal, truth, contour, upper);
    ASSERT_FALSE(upper.empty());
    Cuboid start = truth;
    start.center_in_plane += cv::Point2d(4, -3);
    start.yaw_rad += 0.08;
    start.length_mm += 5, start.width_mm -= 4, start.height_mm = 30;
    const CuboidFitReport fit = fit_cuboid(cal, contour, upper, {start}, {});
    ASSERT_TRUE(fit.cuboid) << fit.reason;
    EXPECT_TRUE(fit.reliable) << fit.rms_px;
    EXPECT_NEAR(fit.cuboid->center_in_plane.x, truth.center_in_plane.x, 0.2);
    EXPECT_NEAR(fit.cuboid->center_in_plane.y, truth.center_in_plane.y, 0.2);
    EXPECT_NEAR(fit.cuboid->yaw_rad, truth.yaw_rad, 0.01);
    EXPECT_NEAR(fit.cuboid->length_mm, truth.length_mm, 0.5);
    EXPECT_NEAR(fit.cuboid->width_mm, truth.width_mm, 0.5);
    EXPECT_NEAR(fit.cuboid->height_mm, truth.height_mm, 0.5);
  }
}

TEST(CuboidFit, NeedsAPose) {
  PlaneCalibration cal;
  const CuboidFitReport fit =
      fit_cuboid(cal, std::vector<cv::Point>(20, cv::Point(1, 1)), {}, {Cuboid{}}, {});
  EXPECT_FALSE(fit.cuboid);
  EXPECT_FALSE(fit.reason.empty());
}

TEST(CuboidCorners, BottomThenTopCounterClockwise) {
  Cuboid c;
  c.center_in_plane = {10, 20};
  c.length_mm = 4, c.width_mm = 2, c.height_mm = 3;
  const auto k = cuboid_corners(c);
  EXPECT_EQ(k[0], cv::Point3d(8, 19, 0));
  EXPECT_EQ(k[2], cv::Point3d(12, 21, 0));
  EXPECT_EQ(k[6], cv::Point3d(12, 21, 3));
}

}  // namespace
}  // namespace camruler::plane
