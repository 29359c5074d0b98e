#include "camruler/stereo/rectifier.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace camruler::stereo {

Rectifier::Rectifier(const StereoCalibration& c) : size_(c.image_size) {
  cv::initUndistortRectifyMap(c.left_camera_matrix, c.left_distortion, c.left_rectification,
                              c.left_projection, size_, CV_16SC2, left_map1_, left_map2_);
  cv::initUndistortRectifyMap(c.right_camera_matrix, c.right_distortion, c.right_rectification,
                              c.right_projection, size_, CV_16SC2, right_map1_, right_map2_);
}

void Rectifier::rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat& left_rectified,
                        cv::Mat& right_rectified) const {
  cv::remap(left, left_rectified, left_map1_, left_map2_, cv::INTER_LINEAR);
  cv::remap(right, right_rectified, right_map1_, right_map2_, cv::INTER_LINEAR);
}

}  // namespace camruler::stereo
