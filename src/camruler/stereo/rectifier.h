// Undistortion and rectification of stereo frames from a StereoCalibration: the maps are built
// once (cv::initUndistortRectifyMap) and applied per frame with cv::remap.
#pragma once

#include "camruler/stereo/stereo_calibration.h"

#include <opencv2/core.hpp>

namespace camruler::stereo {

class Rectifier {
 public:
  // Requires calibration.has_rectification() and has_intrinsics().
  explicit Rectifier(const StereoCalibration& calibration);
  cv::Size image_size() const { return size_; }
  void rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat& left_rectified,
               cv::Mat& right_rectified) const;

 private:
  cv::Size size_;
  cv::Mat left_map1_, left_map2_, right_map1_, right_map2_;
};

}  // namespace camruler::stereo
