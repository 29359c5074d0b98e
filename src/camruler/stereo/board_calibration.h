// Chessboard calibration of one camera and of a stereo pair, with the diagnostics a user needs to
// decide whether a calibration is good: RMS reprojection error per camera and for the pair, the
// error of every view, image coverage, and the views worth dropping.
//
//   BoardSpec board{{9, 6}, 25.0};
//   std::vector<BoardView> views;             // one per image pair, from find_board_corners
//   StereoCalibrationReport report = calibrate_stereo(left_views, right_views, size, board);
//   if (!report.ok) ... report.reason ...;    // report.calibration holds M1 D1 ... Q
#pragma once

#include "camruler/stereo/stereo_calibration.h"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace camruler::stereo {

struct BoardSpec {
  cv::Size inner_corners{9, 6};  // corners per row (columns) x per column (rows)
  double square_mm = 25.0;       // side of one square; sets the units of T and of distances

  // Corner positions on the board plane z = 0, row by row, in mm.
  std::vector<cv::Point3f> corners_in_board() const;
};

// Inner corners in image pixels (sub-pixel refined), in findChessboardCorners order, or nullopt
// when the whole board is not found.
std::optional<std::vector<cv::Point2f>> find_board_corners(const cv::Mat& image,
                                                           const BoardSpec& board);

struct CalibrationOptions {
  int distortion_flags = 0;       // extra cv::CALIB_* flags (e.g. cv::CALIB_FIX_K3)
  double drop_view_factor = 2.0;  // a view is worth dropping above factor x median view error
  double drop_view_min_px = 0.5;  // ... and above this error
  double min_coverage = 0.5;      // warn when the corners cover less of the image than this
  int min_views = 3;              // fewer views are refused
  double rectify_alpha = 0;       // cv::stereoRectify alpha: 0 only valid pixels, 1 all pixels
};

struct CameraCalibrationReport {
  bool ok = false;
  std::string reason;  // why not ok
  CameraCalibration calibration;
  std::vector<double> view_rms_px;  // per view
  double coverage = 0;              // fraction of an 8x6 grid of image cells that corners fall in
  std::vector<int> views_to_drop;   // indices into the views, worst first
  std::vector<std::string> warnings;
};

struct StereoCalibrationReport {
  bool ok = false;
  std::string reason;
  StereoCalibration calibration;        // with rectification (R1 R2 P1 P2 Q)
  CameraCalibrationReport left, right;  // each camera on its own, before the joint refinement
  std::vector<double> view_rms_left_px, view_rms_right_px;  // per pair, after the joint fit
  std::vector<int> views_to_drop;
  std::vector<std::string> warnings;
};

// Calibrates one camera from the board corners of each view (all views of one image size).
CameraCalibrationReport calibrate_camera(const std::vector<std::vector<cv::Point2f>>& views,
                                         cv::Size image_size, const BoardSpec& board,
                                         const CalibrationOptions& options = {});

// Calibrates a pair: each camera on its own, then jointly (cv::stereoCalibrate refining both
// intrinsics and the extrinsics), then rectification (cv::stereoRectify). left_views[i] and
// right_views[i] are the same board pose.
StereoCalibrationReport calibrate_stereo(const std::vector<std::vector<cv::Point2f>>& left_views,
                                         const std::vector<std::vector<cv::Point2f>>& right_views,
                                         cv::Size image_size, const BoardSpec& board,
                                         const CalibrationOptions& options = {});

// Adds or replaces the rectification (R1 R2 P1 P2 Q) of a calibration that has intrinsics and
// extrinsics.
void compute_rectification(StereoCalibration& calibration, double alpha = 0);

}  // namespace camruler::stereo
