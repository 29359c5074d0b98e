#include "camruler/solid/posed_camera.h"

#include <opencv2/calib3d.hpp>

namespace camruler::solid {

std::optional<cv::Point2d> PosedCamera::project(const cv::Point3d& p) const {
  const cv::Vec3d c =
      rotation_cam_from_plane * cv::Vec3d(p.x, p.y, p.z * up_sign) + translation_cam_from_plane;
  if (c[2] <= 1e-6) return std::nullopt;
  const cv::Vec3d q = camera_matrix * c;
  return cv::Point2d(q[0] / q[2], q[1] / q[2]);
}

cv::Point3d PosedCamera::centre_up() const {
  const cv::Vec3d c = -(rotation_cam_from_plane.t() * translation_cam_from_plane);
  return {c[0], c[1], c[2] * up_sign};
}

int camera_side_sign(const cv::Matx33d& r, const cv::Vec3d& t) {
  const cv::Vec3d c = -(r.t() * t);
  return c[2] >= 0 ? 1 : -1;
}

std::vector<cv::Point2f> undistorted(const PosedCamera& camera, std::vector<cv::Point2f> points) {
  if (camera.distortion.empty() || points.empty()) return points;
  const cv::Mat k(camera.camera_matrix);
  cv::undistortPoints(points, points, k, camera.distortion, cv::noArray(), k);
  return points;
}

}  // namespace camruler::solid
