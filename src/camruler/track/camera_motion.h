// Camera-motion compensation (BoT-SORT's global motion compensation, gmc_method sparseOptFlow):
// corners in the previous frame (cv::goodFeaturesToTrack) followed into the current frame by
// pyramidal Lucas-Kanade optical flow, and a 4-dof similarity (rotation, scale, translation)
// fitted with RANSAC (cv::estimateAffinePartial2D), so that moving objects are outliers.
// As Ultralytics' gmc.py, it works on the frame downscaled by 2 and scales the translation back.
//
//   CameraMotionEstimator cmc;
//   for (each frame) { cv::Matx23d current_from_previous = cmc.apply(frame); }
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::track {

struct CameraMotionOptions {
  int downscale = 2;  // work at 1 / downscale resolution
  // Ultralytics uses 1000 corners (quality 0.01, distance 1) and the default 21 x 21 window on 3
  // pyramid levels; 300 spread corners and a 15 x 15 window on 2 levels fit a 4-dof motion as
  // well at a third of the cost (docs/TRACKING.md, bench/track.cpp).
  int max_corners = 300;
  double quality_level = 0.01;
  double min_distance = 5;  // at the working resolution
  int block_size = 3;
  int flow_window = 15;
  int flow_levels = 2;
  double ransac_threshold_px = 3;  // at full resolution
  int min_points = 5;              // fewer tracked points: identity
};

struct CameraMotionReport {
  cv::Matx23d current_from_previous = cv::Matx23d(1, 0, 0, 0, 1, 0);  // maps previous pixels
  int points_tracked = 0;
  int inliers = 0;
  bool estimated = false;  // false: first frame, too few points or no fit (identity returned)
};

class CameraMotionEstimator {
 public:
  explicit CameraMotionEstimator(CameraMotionOptions options = {}) : options_(options) {}
  // BGR or gray frame; frames of a new size restart the estimator (identity).
  CameraMotionReport apply(const cv::Mat& frame);
  void reset();

 private:
  CameraMotionOptions options_;
  cv::Mat previous_gray_;
  std::vector<cv::Point2f> previous_points_;
};

}  // namespace camruler::track
