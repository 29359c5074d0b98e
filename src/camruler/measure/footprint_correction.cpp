#include "camruler/measure/footprint_correction.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace camruler::measure {

std::vector<cv::Point2d> correct_footprint(const std::vector<cv::Point2d>& contour_in_image,
                                           const PlaneHomography& sheet_from_image,
                                           const Rigid3d& cam_from_sheet, const cv::Matx33d& K,
                                           double height_mm) {
  const std::vector<cv::Point2d> at_base = sheet_from_image.map(contour_in_image);
  const PlaneHomography raised_from_image =
      PlaneHomography(image_from_raised_plane(cam_from_sheet, K, height_mm)).inverse();
  const std::vector<cv::Point2d> at_top = raised_from_image.map(contour_in_image);
  // Intersect by rasterising both at 20 px/mm.
  const double r = 20.0;
  cv::Rect2d bounds = cv::boundingRect(std::vector<cv::Point2f>(at_base.begin(), at_base.end()));
  bounds |= cv::Rect2d(cv::boundingRect(std::vector<cv::Point2f>(at_top.begin(), at_top.end())));
  const cv::Point2d origin = bounds.tl() - cv::Point2d(1, 1);
  const cv::Size size(int((bounds.width + 2) * r) + 1, int((bounds.height + 2) * r) + 1);
  auto raster = [&](const std::vector<cv::Point2d>& poly) {
    cv::Mat mask = cv::Mat::zeros(size, CV_8U);
    std::vector<cv::Point> pts;
    pts.reserve(poly.size());
    // fillPoly with 8 fractional bits keeps the raster sub-pixel accurate.
    for (const auto& p : poly) pts.emplace_back(cv::Point((p - origin) * r * 256.0));
    cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255), cv::LINE_8, 8);
    return mask;
  };
  const cv::Mat both = raster(at_base) & raster(at_top);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(both, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  if (contours.empty()) return at_base;
  const auto& c = *std::max_element(
      contours.begin(), contours.end(),
      [](const auto& a, const auto& b) { return cv::contourArea(a) < cv::contourArea(b); });
  std::vector<cv::Point2d> out;
  for (const auto& p : c) out.push_back(origin + cv::Point2d(p) / r);
  return out;
}

}  // namespace camruler::measure
