// Reading a small matrix (a camera matrix, distortion coefficients, a homography) from an OpenCV
// FileStorage node without trusting its header: OpenCV allocates rows x cols as the file says
// before it reads the data, so "rows: 100000" in a 300-byte file costs gigabytes. The header is
// checked against the data actually present first.
#pragma once

#include <opencv2/core.hpp>

namespace camruler::io {

// The most elements a calibration matrix of camruler has (OpenCV's 14 distortion coefficients,
// a 4x4 disparity-to-depth matrix).
inline constexpr int kMaxCalibrationMatrixElements = 64;

// A "!!opencv-matrix" node whose rows x cols x channels equals the number of values in its data
// and is at most max_elements: read into out (its stored type). False for anything else, out
// untouched.
bool read_small_matrix(const cv::FileNode& node, cv::Mat& out,
                       int max_elements = kMaxCalibrationMatrixElements);

}  // namespace camruler::io
