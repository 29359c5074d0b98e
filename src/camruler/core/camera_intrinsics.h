// A camera's intrinsics: OpenCV's camera matrix K and lens distortion, with the image size they
// were calibrated for. The one intrinsics type of camruler: what `camruler calibrate` writes, what
// the plane and stereo calibration readers return, what the synthetic cameras expose.
//
//   auto k = camruler::CameraIntrinsics::pinhole({1600, 1200}, 1400, {800, 600});
//   std::optional<cv::Point2d> px = k.project({10, 5, 500});   // a point in the camera frame
//
// Camera frame: x right, y down, z forward (OpenCV). Distortion in OpenCV's order
// k1 k2 p1 p2 [k3 [k4 k5 k6 ...]]; project() applies k1 k2 p1 p2 k3 (the terms camruler
// calibrates), the rational and thin-prism terms beyond them are not applied.
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler {

struct CameraIntrinsics {
  cv::Matx33d camera_matrix = cv::Matx33d::eye();  // K = [fx 0 cx; 0 fy cy; 0 0 1], px
  std::vector<double> distortion;                  // empty: none
  cv::Size image_size;                             // px; 0x0: unknown (not checked)

  // Square pixels, focal length f_px, no distortion.
  static CameraIntrinsics pinhole(cv::Size image_size, double f_px, cv::Point2d principal_point);

  double fx() const { return camera_matrix(0, 0); }
  double fy() const { return camera_matrix(1, 1); }
  cv::Point2d principal_point() const { return {camera_matrix(0, 2), camera_matrix(1, 2)}; }
  bool has_distortion() const;
  // The (distorted) pixel of a point in the camera frame; nullopt on or behind the image plane.
  std::optional<cv::Point2d> project(const cv::Vec3d& point_in_cam) const;
};

}  // namespace camruler
