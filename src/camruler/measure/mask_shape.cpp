#include "camruler/measure/mask_shape.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <vector>

namespace camruler::measure {

double mask_solidity(const cv::Mat& mask) {
  std::vector<cv::Point> points;
  cv::findNonZero(mask, points);
  if (points.size() < 3) return 0;
  std::vector<cv::Point> hull;
  cv::convexHull(points, hull);
  const double hull_area = cv::contourArea(hull);
  return hull_area > 0 ? std::min(1.0, cv::countNonZero(mask) / hull_area) : 0;
}

cv::Mat largest_piece(const cv::Mat& mask) {
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = 0, best_area = 0;
  for (int label = 1; label < count; ++label)
    if (stats.at<int>(label, cv::CC_STAT_AREA) > best_area)
      best = label, best_area = stats.at<int>(label, cv::CC_STAT_AREA);
  return best ? cv::Mat(labels == best) : cv::Mat::zeros(mask.size(), CV_8U);
}

}  // namespace camruler::measure
