// A pinhole camera posed over a plane: what the solid fits need to project a 3D point given in
// the plane's frame (mm, z along the plane's normal) into the image.
//
//   PosedCamera camera{K, R, t, {}, -1};        // x_cam = R * (X, Y, up_sign * h) + t
//   std::optional<cv::Point2d> p = camera.project({10, 20, 5});   // 5 mm above (10, 20)
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler::solid {

struct PosedCamera {
  cv::Matx33d camera_matrix = cv::Matx33d::eye();
  cv::Matx33d rotation_cam_from_plane = cv::Matx33d::eye();
  cv::Vec3d translation_cam_from_plane{0, 0, 0};  // plane origin in the camera frame (mm)
  std::vector<double> distortion;                 // OpenCV k1 k2 p1 p2 [k3]; empty: none
  int up_sign = -1;  // plane z sign pointing towards the camera (+1 or -1)

  // The undistorted pixel of the plane-frame point (x, y, height above the plane); nullopt behind
  // the camera.
  std::optional<cv::Point2d> project(const cv::Point3d& point_up) const;
  // Camera centre in the plane frame, z as height above the plane.
  cv::Point3d centre_up() const;
};

// up_sign from a pose: the sign of the camera centre's z in the plane frame.
int camera_side_sign(const cv::Matx33d& rotation_cam_from_plane,
                     const cv::Vec3d& translation_cam_from_plane);

// Image points with the camera's lens distortion removed (pixels of the same camera matrix).
std::vector<cv::Point2f> undistorted(const PosedCamera& camera, std::vector<cv::Point2f> points);

}  // namespace camruler::solid
