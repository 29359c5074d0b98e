#include "camruler/measure/cast_shadow.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <vector>

namespace camruler::measure {

cv::Mat shadow_like_pixels(const cv::Mat& luma_ratio, const cv::Mat& chroma,
                           const CastShadowOptions& options) {
  return (luma_ratio >= options.min_luma_ratio) & (luma_ratio <= options.max_luma_ratio) &
         (chroma <= options.max_chroma);
}

namespace {

cv::Vec3f chroma_shift(const cv::Vec3b& p, const cv::Vec3f& q) {
  const cv::Vec3f r(p[0] / q[0], p[1] / q[1], p[2] / q[2]);
  const float luma = 0.114f * r[0] + 0.587f * r[1] + 0.299f * r[2];
  const cv::Vec3f l(luma, luma, luma);
  return (r - l) / std::max(luma, 0.05f);
}

}  // namespace

cv::Mat coloured_like(const cv::Mat& bgr_u8, const cv::Mat& paper, const cv::Mat& core,
                      double min_mean_shift) {
  cv::Mat out = cv::Mat::zeros(bgr_u8.size(), CV_8U);
  cv::Vec3d mean(0, 0, 0);
  int n = 0;
  for (int y = 0; y < core.rows; ++y)
    for (int x = 0; x < core.cols; ++x)
      if (core.at<uchar>(y, x)) {
        mean += cv::Vec3d(chroma_shift(bgr_u8.at<cv::Vec3b>(y, x), paper.at<cv::Vec3f>(y, x)));
        ++n;
      }
  if (n == 0) return out;
  mean /= n;
  const double length2 = mean.dot(mean);
  if (length2 < min_mean_shift * min_mean_shift) return out;
  const cv::Vec3f direction(mean / length2);
  for (int y = 0; y < out.rows; ++y) {
    const cv::Vec3b* p = bgr_u8.ptr<cv::Vec3b>(y);
    const cv::Vec3f* q = paper.ptr<cv::Vec3f>(y);
    uchar* o = out.ptr<uchar>(y);
    for (int x = 0; x < out.cols; ++x)
      o[x] = chroma_shift(p[x], q[x]).dot(direction) >= 0.5f ? 255 : 0;
  }
  return out;
}

cv::Mat foreign_shadow(const cv::Mat& shadow_like, const cv::Mat& bgr_u8, const cv::Mat& paper,
                       const cv::Mat& core) {
  const cv::Mat own_colour = coloured_like(bgr_u8, paper, core);
  if (cv::countNonZero(own_colour) == 0) return cv::Mat::zeros(shadow_like.size(), CV_8U);
  return shadow_like & ~own_colour;
}

cv::Mat with_holes_filled(const cv::Mat& mask) {
  // Flood the background from a one-pixel frame: whatever it cannot reach is inside.
  cv::Mat framed;
  cv::copyMakeBorder(mask, framed, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat outside = framed.clone();
  cv::floodFill(outside, cv::Point(0, 0), cv::Scalar(255), nullptr, cv::Scalar(), cv::Scalar(), 4);
  cv::Mat filled = framed | ~outside;
  return filled(cv::Rect(1, 1, mask.cols, mask.rows)).clone();
}

cv::Mat without_cast_shadow(const cv::Mat& region, const cv::Mat& shadow_like,
                            const CastShadowOptions& options) {
  cv::Mat own = region & ~shadow_like;
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3));
  cv::morphologyEx(own, own, cv::MORPH_OPEN, k3);
  const int region_area = cv::countNonZero(region);
  if (region_area == 0 || cv::countNonZero(own) < options.min_own_fraction * region_area)
    return region.clone();
  // The own part's convex hull: shadows fall outside an object's outline, while grey prints
  // and shadow-coloured bands between its coloured parts lie inside it.
  // Specks of colour in the shadow (noise, its tinted rim) would widen the hull: only pieces of
  // a real share of the own part count.
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(own, labels, stats, centroids, 8, CV_32S);
  int largest = 0;
  for (int label = 1; label < count; ++label)
    largest = std::max(largest, stats.at<int>(label, cv::CC_STAT_AREA));
  std::vector<cv::Point> points;
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x)
      if (l[x] > 0 && stats.at<int>(l[x], cv::CC_STAT_AREA) * 20 >= largest)
        points.emplace_back(x, y);
  }
  std::vector<cv::Point> hull;
  cv::convexHull(points, hull);
  cv::Mat kept = cv::Mat::zeros(region.size(), CV_8U);
  cv::fillConvexPoly(kept, hull, cv::Scalar(255));
  cv::dilate(kept, kept, k3);
  return kept & region;
}

}  // namespace camruler::measure
