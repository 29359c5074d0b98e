#include "camruler/measure/touching_objects.h"

#include "camruler/measure/mask_shape.h"
#include "camruler/measure/seeded_rng.h"

#include <opencv2/imgproc.hpp>

#include <vector>

namespace camruler::measure {

std::vector<cv::Mat> split_touching_objects(const cv::Mat& region, const cv::Mat& bgr,
                                            const TouchingSplitOptions& options) {
  const cv::Rect box = cv::boundingRect(region);
  const int area = cv::countNonZero(region);
  if (area < 50 || mask_solidity(region(box)) > options.max_union_solidity) return {region};
  cv::Mat lab;
  cv::Mat bgr_f;
  bgr(box).convertTo(bgr_f, CV_32FC3, 1.0 / 255);
  cv::cvtColor(bgr_f, lab, cv::COLOR_BGR2Lab);
  std::vector<cv::Point> points;
  cv::findNonZero(region(box), points);
  cv::Mat samples(int(points.size()), 3, CV_32F);
  for (size_t i = 0; i < points.size(); ++i) {
    const cv::Vec3f v = lab.at<cv::Vec3f>(points[i]);
    for (int c = 0; c < 3; ++c) samples.at<float>(int(i), c) = v[c];
  }
  cv::Mat cluster, centres;
  {
    const SeededRng rng(seed_from_pixels(bgr(box)));
    cv::kmeans(samples, 2, cluster,
               cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 20, 0.5), 3,
               cv::KMEANS_PP_CENTERS, centres);
  }
  if (cv::norm(centres.row(0), centres.row(1)) < options.min_colour_distance) return {region};
  cv::Mat part[2] = {cv::Mat::zeros(box.size(), CV_8U), cv::Mat::zeros(box.size(), CV_8U)};
  for (size_t i = 0; i < points.size(); ++i)
    part[cluster.at<int>(int(i)) ? 1 : 0].at<uchar>(points[i]) = 255;
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3));
  for (auto& p : part) {
    cv::morphologyEx(p, p, cv::MORPH_OPEN, k3);
    p = largest_piece(p);
    if (cv::countNonZero(p) < options.min_part_fraction * area ||
        mask_solidity(p) < options.min_part_solidity)
      return {region};
  }
  // Every pixel of the region goes to the nearer part.
  cv::Mat distance[2];
  for (int k = 0; k < 2; ++k) cv::distanceTransform(~part[k], distance[k], cv::DIST_L2, 3);
  std::vector<cv::Mat> out(2);
  for (int k = 0; k < 2; ++k) {
    out[size_t(k)] = cv::Mat::zeros(region.size(), CV_8U);
    cv::Mat mine = (k == 0 ? distance[0] <= distance[1] : distance[1] < distance[0]) & region(box);
    out[size_t(k)](box).setTo(255, largest_piece(mine));
  }
  return out;
}

}  // namespace camruler::measure
