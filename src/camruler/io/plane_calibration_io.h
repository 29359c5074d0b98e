// Work-plane calibrations (camruler plane calibrate) in OpenCV FileStorage files (YAML, or XML by
// the extension), so that a fixed camera is calibrated once. Keys: format ("camruler-plane-1"),
// image_width, image_height, board_inner_cols, board_inner_rows, square_mm, origin ("tl" ...),
// x_clockwise, finder, plane_from_image (3x3), mm_per_px, origin_in_image, board_width_mm,
// board_height_mm, corners_along_x, corners_along_y, corners_in_image (N x 2), rms_mm, up_sign,
// and when the pose is known: camera_matrix, distortion_coefficients, rotation_cam_from_plane,
// translation_cam_from_plane, pose_from_given_intrinsics, tilt_deg; and when the empty cell's
// photo is kept (PlaneCalibration::background): background_image (its path relative to the
// calibration file's folder), background_width, background_height, background_hash.
//
// Camera intrinsics are read from `camruler calibrate`'s files (OpenCV calibration sample keys
// camera_matrix, distortion_coefficients, image_width, image_height), or M1/D1 of a stereo file.
#pragma once

#include "camruler/core/status.h"
#include "camruler/plane/board_calibration.h"

#include <string>
#include <variant>

namespace camruler::io {

// Returns an error sentence, or an empty string on success.
std::string write_plane_calibration(const std::string& path,
                                    const plane::PlaneCalibration& calibration);
Result<plane::PlaneCalibration> read_plane_calibration(const std::string& path);

// The reference to the photo at `path` for PlaneCalibration::background: the path as given, the
// image's size as loaded (the caller has decoded it) and the hash of its bytes; or a sentence.
std::variant<plane::BackgroundReference, std::string> describe_background_file(
    const std::string& path, cv::Size image_size);
// "" when the file named by `background` exists and has the same bytes as when it was kept; else
// a sentence saying what changed. The image's size is the caller's to check once decoded.
std::string verify_background_file(const plane::BackgroundReference& background);

Result<CameraIntrinsics> read_camera_intrinsics(const std::string& path);

}  // namespace camruler::io
