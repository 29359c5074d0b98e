// Camera and stereo calibrations in OpenCV FileStorage files (YAML, or XML by the file's
// extension), with the key names of OpenCV's stereo sample (samples/cpp/stereo_calib.cpp):
// M1 D1 M2 D2 (its intrinsics.yml), R T R1 R2 P1 P2 Q (its extrinsics.yml), and E F, plus
// image_width / image_height and the RMS errors. Reading accepts OpenCV's own pair of files too:
// read the intrinsics file, then merge the extrinsics file into the result.
//
// A single camera is written with the keys of OpenCV's calibration sample: camera_matrix,
// distortion_coefficients, image_width, image_height, avg_reprojection_error.
#pragma once

#include "camruler/core/status.h"
#include "camruler/stereo/stereo_calibration.h"

#include <string>
#include <variant>

namespace camruler::io {

// Writes every non-empty matrix; returns an error sentence, or an empty string on success.
std::string write_stereo_calibration(const std::string& path,
                                     const stereo::StereoCalibration& calibration);
// Reads a file written by write_stereo_calibration or by OpenCV's stereo sample. Requires M1 D1
// M2 D2 (unless `merge_into` already has them); R1 R2 P1 P2 Q are optional (the caller can
// compute them). image_size is (0, 0) when the file does not say.
Result<stereo::StereoCalibration> read_stereo_calibration(
    const std::string& path, const stereo::StereoCalibration* merge_into = nullptr);

std::string write_camera_calibration(const std::string& path,
                                     const stereo::CameraCalibration& calibration);
Result<stereo::CameraCalibration> read_camera_calibration(const std::string& path);

}  // namespace camruler::io
