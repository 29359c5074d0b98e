#include "camruler/track/camera_motion.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace camruler::track {

void CameraMotionEstimator::reset() {
  previous_gray_.release();
  previous_points_.clear();
}

CameraMotionReport CameraMotionEstimator::apply(const cv::Mat& frame) {
  CameraMotionReport report;
  if (frame.empty()) return report;
  cv::Mat gray;
  if (frame.channels() == 3) {
    cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
  } else if (frame.channels() == 4) {
    cv::cvtColor(frame, gray, cv::COLOR_BGRA2GRAY);
  } else {
    gray = frame;
  }
  if (gray.depth() != CV_8U) gray.convertTo(gray, CV_8U);
  const int s = std::max(1, options_.downscale);
  if (s > 1) cv::resize(gray, gray, cv::Size(gray.cols / s, gray.rows / s), 0, 0, cv::INTER_LINEAR);

  std::vector<cv::Point2f> points;
  cv::goodFeaturesToTrack(gray, points, options_.max_corners, options_.quality_level,
                          options_.min_distance, cv::noArray(), options_.block_size, false, 0.04);
  if (previous_gray_.empty() || previous_gray_.size() != gray.size() || previous_points_.empty()) {
    previous_gray_ = gray.clone();
    previous_points_ = std::move(points);
    return report;
  }
  std::vector<cv::Point2f> next;
  std::vector<unsigned char> status;
  std::vector<float> error;
  cv::calcOpticalFlowPyrLK(previous_gray_, gray, previous_points_, next, status, error,
                           cv::Size(options_.flow_window, options_.flow_window),
                           options_.flow_levels);
  std::vector<cv::Point2f> from, to;
  for (size_t i = 0; i < status.size(); ++i) {
    if (!status[i]) continue;
    from.push_back(previous_points_[i]);
    to.push_back(next[i]);
  }
  report.points_tracked = int(from.size());
  if (int(from.size()) >= options_.min_points) {
    std::vector<unsigned char> inliers;
    cv::Mat H = cv::estimateAffinePartial2D(from, to, inliers, cv::RANSAC,
                                            options_.ransac_threshold_px / s);
    if (!H.empty()) {
      H.convertTo(H, CV_64F);
      report.current_from_previous = cv::Matx23d(H.ptr<double>());
      report.current_from_previous(0, 2) *= s;
      report.current_from_previous(1, 2) *= s;
      report.estimated = true;
      for (unsigned char v : inliers) report.inliers += v;
    }
  }
  previous_gray_ = gray.clone();
  previous_points_ = std::move(points);
  return report;
}

}  // namespace camruler::track
