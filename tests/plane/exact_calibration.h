// Test helper: the exact PlaneCalibration of a generated work-plane camera, whose plane frame is
// the synthetic board frame (z up, towards the camera).
#pragma once

#include "camruler/plane/board_calibration.h"
#include "camruler/synth/workplane_scene.h"

namespace camruler::plane {

inline PlaneCalibration calibration_of(const synth::WorkplaneCamera& cam) {
  PlaneCalibration cal;
  cal.image_size = {cam.width, cam.height};
  CameraPose pose;
  pose.intrinsics.camera_matrix = cam.intrinsics();
  pose.cam_from_plane.rotation = cam.cam_from_board.rotation;
  pose.cam_from_plane.translation = cam.cam_from_board.translation;
  pose.from_given_intrinsics = true;
  cal.pose = pose;
  cal.up_sign = 1;
  const cv::Matx33d& r = pose.cam_from_plane.rotation;
  const cv::Vec3d& t = pose.cam_from_plane.translation;
  const cv::Matx33d image_from_plane =
      pose.intrinsics.camera_matrix *
      cv::Matx33d(r(0, 0), r(0, 1), t[0], r(1, 0), r(1, 1), t[1], r(2, 0), r(2, 1), t[2]);
  cal.plane_from_image = image_from_plane.inv();
  return cal;
}

}  // namespace camruler::plane
