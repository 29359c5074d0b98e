#include "camruler/plane/height_from_edges.h"
#include "camruler/plane/cuboid_fit.h"
#include "camruler/synth/workplane_scene.h"
#include "exact_calibration.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camruler::plane {
namespace {

// E_u: the top face's edges above the sides that face the camera; E_l: the bottom edges below
// them. Sampled every `step_px` or so, optionally rounded to whole pixels as masks give them.
void box_edges(const PlaneCalibration& cal, const Cuboid& box, bool round,
               std::vector<cv::Point2d>& upper, std::vector<cv::Point2d>& lower) {
  const auto k = cuboid_corners(box);
  const cv::Matx33d rt = cal.pose->cam_from_plane.rotation.t();
  const cv::Vec3d eye = -(rt * cal.pose->cam_from_plane.translation);
  auto px = [&](const cv::Point3d& p) {
    cv::Point2d q = *pixel_from_plane(cal, p);
    if (round) q = {std::round(q.x), std::round(q.y)};
    return q;
  };
  for (int e = 0; e < 4; ++e) {
    const cv::Point3d a = k[size_t(e)], b = k[size_t((e + 1) % 4)];
    const cv::Point3d mid = 0.5 * (a + b);
    const cv::Vec3d outward(mid.x - box.center_in_plane.x, mid.y - box.center_in_plane.y, 0);
    if (outward.dot(eye - cv::Vec3d(mid.x, mid.y, mid.z)) <= 0) continue;  // side faces away
    for (int s = 0; s <= 100; ++s) {
      const cv::Point3d bottom = a + (b - a) * (s / 100.0);
      const cv::Point3d top(bottom.x, bottom.y, box.height_mm);
      lower.push_back(px(bottom));
      if (s > 5 && s < 95) upper.push_back(px(top));  // corners are shared with other edges
    }
  }
}

TEST(HeightFromEdges, RecoversTheHeightOfExactEdges) {
  for (double tilt_deg : {15.0, 25.0, 40.0}) {
    SCOPED_TRACE(tilt_deg);
    const double t = tilt_deg * CV_PI / 180;
    const cv::Point3d target(150, 110, 0);
    const synth::WorkplaneCamera cam = synth::look_at_board(
        target + cv::Point3d(0.3 * 550 * std::sin(t), -550 * std::sin(t), 550 * std::cos(t)),
        target, 0.2, 1500, 1600, 1200);
    const PlaneCalibration cal = calibration_of(cam);
    for (double h : {10.0, 35.0, 60.0}) {
      const Cuboid box{{170, 90}, 0.4, 60, 40, h};
      std::vector<cv::Point2d> upper, lower;
      box_edges(cal, box, false, upper, lower);
      const auto got = height_from_edges(cal, upper, lower, {});
      ASSERT_TRUE(got);
      EXPECT_NEAR(got->height_mm, h, 0.05);
      EXPECT_LT(got->mean_distance_px, 0.5);  // E_l is rasterised to whole pixels
      // Whole pixels, as masks give the edges: still within a fraction of a millimetre.
      upper.clear(), lower.clear();
      box_edges(cal, box, true, upper, lower);
      const auto rounded = height_from_edges(cal, upper, lower, {});
      ASSERT_TRUE(rounded);
      EXPECT_NEAR(rounded->height_mm, h, 0.3);
    }
  }
}

TEST(HeightFromEdges, NeedsThePoseAndEnoughPoints) {
  const synth::WorkplaneCamera cam =
      synth::look_at_board({150, -200, 450}, {150, 110, 0}, 0, 1500, 1600, 1200);
  PlaneCalibration cal = calibration_of(cam);
  std::vector<cv::Point2d> upper, lower;
  box_edges(cal, Cuboid{{150, 110}, 0, 50, 50, 30}, false, upper, lower);
  EXPECT_FALSE(height_from_edges(cal, {upper.begin(), upper.begin() + 3}, lower, {}));
  cal.pose.reset();
  EXPECT_FALSE(height_from_edges(cal, upper, lower, {}));
}

}  // namespace
}  // namespace camruler::plane
