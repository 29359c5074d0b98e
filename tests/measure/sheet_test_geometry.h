// Test helper: the image corners of a rectangle on a table seen by a pinhole camera, for the
// sheet tests (exact geometry, no rendering).
#pragma once

#include "camruler/measure/sheet_quad.h"

#include <opencv2/core.hpp>

#include <cmath>

namespace camruler::measure::testing {

// Corners of a w x h mm rectangle, centred on the optical axis 500 mm away and turned by
// `yaw_deg` in its plane, seen by a camera of focal `f` px tilted by `tilt_deg` about the image's
// x axis, in an image of `size` (principal point at its centre). Corner i is local corner i of
// (-w/2,-h/2) (w/2,-h/2) (w/2,h/2) (-w/2,h/2): sides 0-1 and 2-3 are the w sides.
inline ImageQuad project_rectangle(double w, double h, double f, double tilt_deg, double yaw_deg,
                                   cv::Size size = {1600, 1200}) {
  const double t = tilt_deg * CV_PI / 180, y = yaw_deg * CV_PI / 180;
  const cv::Matx33d K(f, 0, size.width / 2.0, 0, f, size.height / 2.0, 0, 0, 1);
  const cv::Matx33d R(1, 0, 0, 0, std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t));
  const cv::Vec3d centre(0, 0, 500);
  const cv::Point2d local[4] = {{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}};
  ImageQuad q;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d p(local[i].x * std::cos(y) - local[i].y * std::sin(y),
                        local[i].x * std::sin(y) + local[i].y * std::cos(y));
    const cv::Vec3d x = K * (R * cv::Vec3d(p.x, p.y, 0) + centre);
    q[i] = {x[0] / x[2], x[1] / x[2]};
  }
  return q;
}

}  // namespace camruler::measure::testing
