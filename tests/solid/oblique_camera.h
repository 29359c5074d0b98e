// Test helpers for the solid fits: an oblique camera over a plane and the outline of a convex
// solid's image, as a segmenter would give it.
#pragma once

#include "camruler/solid/convex_silhouette.h"
#include "camruler/solid/posed_camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace camruler::solid::testing_support {

// A camera `distance_mm` from `target` on the plane, tilted `tilt_deg` from the normal.
inline PosedCamera oblique_camera(double tilt_deg, double distance_mm, cv::Point2d target) {
  const double t = tilt_deg * CV_PI / 180;
  const cv::Vec3d centre(target.x, target.y - distance_mm * std::sin(t), distance_mm * std::cos(t));
  const cv::Vec3d forward = cv::normalize(cv::Vec3d(target.x, target.y, 0) - centre);
  const cv::Vec3d right = cv::normalize(forward.cross(cv::Vec3d(0, 0, 1)));
  const cv::Vec3d down = forward.cross(right);
  PosedCamera camera;
  camera.camera_matrix = cv::Matx33d(1500, 0, 800, 0, 1500, 600, 0, 0, 1);
  camera.rotation_cam_from_plane = cv::Matx33d(right[0], right[1], right[2], down[0], down[1],
                                               down[2], forward[0], forward[1], forward[2]);
  camera.translation_cam_from_plane = -(camera.rotation_cam_from_plane * centre);
  camera.up_sign =
      camera_side_sign(camera.rotation_cam_from_plane, camera.translation_cam_from_plane);
  return camera;
}

// The hull of the projected points, densely resampled as a segmenter's outline would be.
inline std::vector<cv::Point2f> silhouette_of(const PosedCamera& camera,
                                              const std::vector<cv::Point3d>& points) {
  std::vector<cv::Point2f> hull;
  EXPECT_TRUE(projected_hull(camera, points, hull));
  std::vector<cv::Point2f> dense;
  for (size_t k = 0; k < hull.size(); ++k) {
    const cv::Point2f a = hull[k], b = hull[(k + 1) % hull.size()];
    const int steps = std::max(1, int(cv::norm(b - a)));
    for (int s = 0; s < steps; ++s) dense.push_back(a + (b - a) * (float(s) / float(steps)));
  }
  return dense;
}

}  // namespace camruler::solid::testing_support
