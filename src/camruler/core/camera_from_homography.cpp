#include "camruler/core/camera_from_homography.h"

#include <cmath>

namespace camruler {
namespace {

cv::Matx33d centred(const cv::Matx33d& H, const cv::Point2d& c) {
  const cv::Matx33d T(1, 0, -c.x, 0, 1, -c.y, 0, 0, 1);
  return T * H;
}

}  // namespace

std::optional<double> focal_from_homography(const cv::Matx33d& image_from_plane,
                                            const cv::Point2d& principal_point) {
  const cv::Matx33d H = centred(image_from_plane, principal_point);
  const cv::Vec3d h1(H(0, 0), H(1, 0), H(2, 0)), h2(H(0, 1), H(1, 1), H(2, 1));
  // r1 . r2 = 0 with K = diag(f, f, 1): (h1x h2x + h1y h2y) / f^2 + h1z h2z = 0.
  const double a = h1[0] * h2[0] + h1[1] * h2[1];
  const double b = h1[2] * h2[2];
  if (std::abs(b) < 1e-15 || std::abs(a) < 1e-15) return std::nullopt;
  const double f2 = -a / b;
  if (!(f2 > 0)) return std::nullopt;
  // Conditioning: the constraint is meaningless when the perspective terms are tiny.
  const double n1 = std::hypot(h1[0], h1[1]), n2 = std::hypot(h2[0], h2[1]);
  const double f = std::sqrt(f2);
  if (std::abs(h1[2]) * f < 1e-3 * n1 && std::abs(h2[2]) * f < 1e-3 * n2) return std::nullopt;
  return f;
}

double axis_scale_ratio(const cv::Matx33d& image_from_plane, const cv::Matx33d& K) {
  const cv::Matx33d M = K.inv() * image_from_plane;
  const double n1 = std::sqrt(M(0, 0) * M(0, 0) + M(1, 0) * M(1, 0) + M(2, 0) * M(2, 0));
  const double n2 = std::sqrt(M(0, 1) * M(0, 1) + M(1, 1) * M(1, 1) + M(2, 1) * M(2, 1));
  return n2 / n1;
}

std::optional<Rigid3d> pose_from_homography(const cv::Matx33d& image_from_plane,
                                            const cv::Matx33d& K) {
  cv::Matx33d M = K.inv() * image_from_plane;
  cv::Vec3d m1(M(0, 0), M(1, 0), M(2, 0)), m2(M(0, 1), M(1, 1), M(2, 1)),
      m3(M(0, 2), M(1, 2), M(2, 2));
  const double scale = 2.0 / (cv::norm(m1) + cv::norm(m2));
  if (!std::isfinite(scale) || scale <= 0) return std::nullopt;
  double s = scale;
  if (m3[2] * s < 0) s = -s;  // the plane origin must lie in front of the camera
  cv::Vec3d r1 = m1 * s, r2 = m2 * s, t = m3 * s;
  cv::Vec3d r3 = r1.cross(r2);
  // Closest rotation (polar decomposition via SVD).
  cv::Matx33d R(r1[0], r2[0], r3[0], r1[1], r2[1], r3[1], r1[2], r2[2], r3[2]);
  cv::SVD svd(cv::Mat(R), cv::SVD::FULL_UV);
  cv::Mat Rm = svd.u * svd.vt;
  if (cv::determinant(Rm) < 0) return std::nullopt;
  return Rigid3d{cv::Matx33d(Rm), t};
}

cv::Matx33d image_from_raised_plane(const Rigid3d& cam_from_plane, const cv::Matx33d& K,
                                    double height_mm) {
  const cv::Matx33d& R = cam_from_plane.rotation;
  // Sheet frame z = r1 x r2 points away from the camera for a non-mirrored view, so "up"
  // (towards the camera) is -z: a raised point is (X, Y, -h).
  cv::Vec3d r3(R(0, 2), R(1, 2), R(2, 2));
  const cv::Vec3d camera_side = cam_from_plane.translation.dot(r3) > 0 ? -r3 : r3;
  const cv::Vec3d t = cam_from_plane.translation + height_mm * camera_side;
  const cv::Matx33d P(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]);
  return K * P;
}

}  // namespace camruler
