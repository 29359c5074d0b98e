#include "camruler/solid/metric_plane_camera.h"

#include <cmath>

namespace camruler::solid {

std::optional<MetricFocal> focal_from_metric_homography(const cv::Matx33d& image_from_plane,
                                                        const cv::Point2d& c, double min_tilt_deg) {
  const cv::Matx33d t(1, 0, -c.x, 0, 1, -c.y, 0, 0, 1);
  const cv::Matx33d h = t * image_from_plane;
  const cv::Vec3d h1(h(0, 0), h(1, 0), h(2, 0)), h2(h(0, 1), h(1, 1), h(2, 1));
  // With w = 1 / f^2 and K = diag(f, f, 1): r1 . r2 = 0 and |r1|^2 = |r2|^2 are linear in w:
  //   (h1x h2x + h1y h2y) w + h1z h2z = 0,  (|h1xy|^2 - |h2xy|^2) w + h1z^2 - h2z^2 = 0.
  const double a1 = h1[0] * h2[0] + h1[1] * h2[1], b1 = h1[2] * h2[2];
  const double a2 = h1[0] * h1[0] + h1[1] * h1[1] - h2[0] * h2[0] - h2[1] * h2[1];
  const double b2 = h1[2] * h1[2] - h2[2] * h2[2];
  const double denominator = a1 * a1 + a2 * a2;
  if (!(denominator > 0)) return std::nullopt;
  const double w = -(a1 * b1 + a2 * b2) / denominator;
  if (!(w > 0) || !std::isfinite(w)) return std::nullopt;
  MetricFocal out;
  out.focal_px = 1 / std::sqrt(w);
  // The plane's normal in the camera frame: r1 x r2 with r = K^-1 h.
  const cv::Vec3d r1(h1[0] / out.focal_px, h1[1] / out.focal_px, h1[2]);
  const cv::Vec3d r2(h2[0] / out.focal_px, h2[1] / out.focal_px, h2[2]);
  const cv::Vec3d normal = r1.cross(r2);
  const double n = cv::norm(normal);
  if (!(n > 0)) return std::nullopt;
  out.tilt_deg = std::acos(std::min(1.0, std::abs(normal[2]) / n)) * 180 / CV_PI;
  if (out.tilt_deg < min_tilt_deg) return std::nullopt;
  return out;
}

}  // namespace camruler::solid
