#include "camruler/core/camera_intrinsics.h"

#include <algorithm>

namespace camruler {

CameraIntrinsics CameraIntrinsics::pinhole(cv::Size image_size, double f_px,
                                           cv::Point2d principal_point) {
  CameraIntrinsics k;
  k.camera_matrix = {f_px, 0, principal_point.x, 0, f_px, principal_point.y, 0, 0, 1};
  k.image_size = image_size;
  return k;
}

bool CameraIntrinsics::has_distortion() const {
  return std::any_of(distortion.begin(), distortion.end(), [](double d) { return d != 0; });
}

std::optional<cv::Point2d> CameraIntrinsics::project(const cv::Vec3d& p) const {
  if (p[2] <= 1e-9) return std::nullopt;
  double x = p[0] / p[2], y = p[1] / p[2];
  if (!distortion.empty()) {
    auto term = [&](size_t i) { return i < distortion.size() ? distortion[i] : 0.0; };
    const double k1 = term(0), k2 = term(1), p1 = term(2), p2 = term(3), k3 = term(4);
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    x = xd, y = yd;
  }
  return cv::Point2d(fx() * x + camera_matrix(0, 2), fy() * y + camera_matrix(1, 2));
}

}  // namespace camruler
