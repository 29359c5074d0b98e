// Calibrated cameras and stereo rigs, as plain data. The field comments name the keys of OpenCV's
// own stereo sample (samples/cpp/stereo_calib.cpp: intrinsics.yml + extrinsics.yml), which
// io/stereo_calibration_io.h reads and writes, so files interoperate with OpenCV tools.
//
// Conventions: the left camera is camera 1. right_from_left maps a point in the left camera frame
// into the right camera frame: x_right = R * x_left + T. T is in the units of the board's square
// size (camruler uses millimetres), so the baseline is |T|.
#pragma once

#include "camruler/core/camera_intrinsics.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <limits>

namespace camruler::stereo {

// One calibrated camera (OpenCV calibration sample keys: camera_matrix, distortion_coefficients,
// image_width, image_height, avg_reprojection_error).
struct CameraCalibration {
  CameraIntrinsics intrinsics;
  double rms_px = std::numeric_limits<double>::quiet_NaN();  // reprojection error, NaN unknown
};

struct StereoCalibration {
  cv::Size image_size;                  // of each camera (both the same)
  cv::Mat left_camera_matrix;           // M1
  cv::Mat left_distortion;              // D1
  cv::Mat right_camera_matrix;          // M2
  cv::Mat right_distortion;             // D2
  cv::Mat rotation_right_from_left;     // R  3x3
  cv::Mat translation_right_from_left;  // T  3x1, board units (mm)
  cv::Mat essential;                    // E
  cv::Mat fundamental;                  // F
  cv::Mat left_rectification;           // R1: rotation of the left camera into the rectified frame
  cv::Mat right_rectification;          // R2
  cv::Mat left_projection;              // P1: 3x4, rectified left camera
  cv::Mat right_projection;             // P2: 3x4, P2(0,3) = -f * baseline
  cv::Mat disparity_to_depth;           // Q: 4x4
  double rms_left_px = std::numeric_limits<double>::quiet_NaN();
  double rms_right_px = std::numeric_limits<double>::quiet_NaN();
  double rms_pair_px = std::numeric_limits<double>::quiet_NaN();

  bool has_intrinsics() const {
    return !left_camera_matrix.empty() && !right_camera_matrix.empty();
  }
  bool has_rectification() const {
    return !left_rectification.empty() && !right_rectification.empty() &&
           !left_projection.empty() && !right_projection.empty();
  }
  // |T| in board units; NaN without extrinsics.
  double baseline() const {
    if (translation_right_from_left.empty()) return std::numeric_limits<double>::quiet_NaN();
    return cv::norm(translation_right_from_left);
  }
  // Focal length of the rectified pair (P1(0,0)), or of the left camera without rectification.
  double focal_px() const {
    if (!left_projection.empty()) return left_projection.at<double>(0, 0);
    if (!left_camera_matrix.empty()) return left_camera_matrix.at<double>(0, 0);
    return std::numeric_limits<double>::quiet_NaN();
  }
};

}  // namespace camruler::stereo
