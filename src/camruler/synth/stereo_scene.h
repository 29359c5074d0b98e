// Stereo scenes: the same SceneSpec rendered from the two cameras of a rig, so that every pixel of
// both images has exact ground truth. The rig can be ideal (rectified by construction) or carry
// what an uncalibrated pair of webcams has: a small relative rotation and lens distortion.
//
//   StereoRigSpec rig = downward_rig(1200, {0, 0}, 550, 640, 480, 75);  // 1.2 m above the table
//   rig.right_rotation_rad = {0.003, 0.008, 0.002};                      // a slightly turned right
//   camera RenderedStereo views = render_stereo(spec, rig);                    // spec.camera is
//   replaced
#pragma once

#include "camruler/synth/scene.h"

#include <opencv2/core.hpp>

#include <optional>

namespace camruler::synth {

struct StereoRigSpec {
  PinholeCamera left;  // pose, intrinsics and distortion of the left camera
  // The right camera's centre is the left one's plus baseline_mm along the left camera's x axis.
  double baseline_mm = 75;
  // Extra rotation of the right camera (Rodrigues vector, radians, in the left camera frame).
  cv::Vec3d right_rotation_rad{0, 0, 0};
  std::optional<cv::Vec<double, 5>> right_distortion;  // nullopt: the left camera's
  double right_focal_scale = 1.0;                      // right focal length = left * this

  PinholeCamera right() const;
  // x_right = R * x_left + T (camera frames, mm): OpenCV's stereoCalibrate convention.
  cv::Matx33d rotation_right_from_left() const;
  cv::Vec3d translation_right_from_left() const;
};

// A rig height_mm above the table point `below_in_world`, both cameras looking straight down,
// world +x to the right in the image.
StereoRigSpec downward_rig(double height_mm, const cv::Point2d& below_in_world, double f_px,
                           int width, int height, double baseline_mm);

struct RenderedStereo {
  cv::Mat left, right;    // CV_8UC3
  SceneTruth left_truth;  // truth of the left view
};

// Renders spec from both cameras (spec.camera is ignored); the right view gets its own sensor
// noise (noise_seed + 1).
RenderedStereo render_stereo(const SceneSpec& spec, const StereoRigSpec& rig);

}  // namespace camruler::synth
