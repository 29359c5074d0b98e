#include "camruler/measure/pale_colour_regions.h"

#include "camruler/measure/cast_shadow.h"
#include "camruler/measure/mask_shape.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace camruler::measure {
namespace {

// Median and robust spread (1.4826 x median absolute deviation) of `values` under `mask`,
// sampled on every second row and column.
std::pair<double, double> median_and_spread(const cv::Mat& values, const cv::Mat& mask) {
  std::vector<float> v;
  for (int y = 0; y < values.rows; y += 2) {
    const float* p = values.ptr<float>(y);
    const uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < values.cols; x += 2)
      if (m[x]) v.push_back(p[x]);
  }
  if (v.empty()) return {0, 0};
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  const float median = *mid;
  for (float& x : v) x = std::abs(x - median);
  std::nth_element(v.begin(), mid, v.end());
  return {median, 1.4826 * *mid};
}

// Area of the largest object (a label image and its statistics) with a pixel in `region`.
int largest_touching(const cv::Mat& labels, const cv::Mat& region, const cv::Mat& stats) {
  int largest = 0;
  for (int y = 0; y < region.rows; ++y) {
    const uchar* r = region.ptr<uchar>(y);
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < region.cols; ++x)
      if (r[x] && l[x] > 0) largest = std::max(largest, stats.at<int>(l[x], cv::CC_STAT_AREA));
  }
  return largest;
}

}  // namespace

cv::Mat pale_colour_regions(const cv::Mat& bgr, const cv::Mat& paper_bgr, const cv::Mat& chroma,
                            const cv::Mat& shadow_like, const cv::Mat& objects,
                            const cv::Mat& on_sheet, double px_per_mm,
                            const PaleColourOptions& options) {
  cv::Mat out = cv::Mat::zeros(chroma.size(), CV_8U);
  if (chroma.empty() || chroma.size() != on_sheet.size()) return out;
  cv::Mat smooth;
  cv::blur(chroma, smooth, cv::Size(5, 5));
  // Objects cover far less than half of the paper: its median and spread are the paper's.
  const cv::Mat paper = on_sheet & ~objects;
  const auto [median, spread] = median_and_spread(smooth, paper);
  const double threshold = std::max(options.min_chroma, median + options.noise_factor * spread);
  cv::Mat candidate = (smooth > threshold) & on_sheet & ~objects;
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3));
  cv::morphologyEx(candidate, candidate, cv::MORPH_OPEN, k3);
  cv::morphologyEx(candidate, candidate, cv::MORPH_CLOSE, k3);

  // Objects found so far, by area: a pale region against a larger object is its penumbra or its
  // tinted side, one against a smaller one (the dark edge line of a pad) is an object of its own.
  cv::Mat object_labels, stats, centroids;
  cv::connectedComponentsWithStats(objects, object_labels, stats, centroids, 8, CV_32S);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(candidate.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const double min_area_px = options.min_area_mm2 * px_per_mm * px_per_mm;
  const cv::Mat k5 = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5));
  for (const auto& contour : contours) {
    if (cv::contourArea(contour) < min_area_px) continue;
    cv::Mat region = cv::Mat::zeros(chroma.size(), CV_8U);
    cv::drawContours(region, std::vector<std::vector<cv::Point>>{contour}, 0, cv::Scalar(255),
                     cv::FILLED);
    region &= candidate;
    // Only the pixels shifted the way the region's core is: paper next to a pale object can
    // depart from the paper model too (the model bends towards the object), but the other way.
    cv::Mat core;
    cv::erode(region, core, k5);
    region = with_holes_filled(
        largest_piece(region & coloured_like(bgr, paper_bgr, core, 0.5 * threshold)));
    const int area = cv::countNonZero(region);
    if (area < min_area_px || mask_solidity(region) < options.min_solidity ||
        cv::countNonZero(region & shadow_like) > options.max_shadow_share * area)
      continue;
    cv::Mat reach;
    cv::dilate(region, reach, k3, cv::Point(-1, -1), 2);
    if (largest_touching(object_labels, reach, stats) > options.max_touching_share * area) continue;
    out |= region;
  }
  return out;
}

}  // namespace camruler::measure
