#include "camruler/measure/cast_shadow.h"

#include <opencv2/imgproc.hpp>

#include <vector>

namespace camruler::measure {

cv::Mat shadow_like_pixels(const cv::Mat& luma_ratio, const cv::Mat& chroma,
                           const CastShadowOptions& options) {
  return (luma_ratio >= options.min_luma_ratio) & (luma_ratio <= options.max_luma_ratio) &
         (chroma <= options.max_chroma);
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
  std::vector<cv::Point> points;
  cv::findNonZero(own, points);
  std::vector<cv::Point> hull;
  cv::convexHull(points, hull);
  cv::Mat kept = cv::Mat::zeros(region.size(), CV_8U);
  cv::fillConvexPoly(kept, hull, cv::Scalar(255));
  cv::dilate(kept, kept, k3);
  return kept & region;
}

}  // namespace camruler::measure
