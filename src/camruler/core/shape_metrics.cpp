#include "camruler/core/shape_metrics.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler {

ShapeMetrics compute_shape_metrics(const std::vector<cv::Point2d>& outline_mm) {
  ShapeMetrics m;
  if (outline_mm.size() < 3) return m;
  std::vector<cv::Point2f> pts(outline_mm.begin(), outline_mm.end());
  // Centre the points before the float conversion so that large coordinates keep precision.
  cv::Point2d origin = outline_mm.front();
  for (size_t i = 0; i < pts.size(); ++i) pts[i] = cv::Point2f(outline_mm[i] - origin);

  const cv::RotatedRect rect = cv::minAreaRect(pts);
  m.length_mm = std::max(rect.size.width, rect.size.height);
  m.width_mm = std::min(rect.size.width, rect.size.height);
  double angle = rect.angle + (rect.size.width >= rect.size.height ? 0.0 : 90.0);
  angle = std::fmod(angle + 360.0, 180.0);
  m.angle_deg = angle;

  double min_x = outline_mm[0].x, max_x = min_x, min_y = outline_mm[0].y, max_y = min_y;
  for (const auto& p : outline_mm) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  m.extent_x_mm = max_x - min_x;
  m.extent_y_mm = max_y - min_y;
  m.diagonal_mm = box_diagonal(m.extent_x_mm, m.extent_y_mm);

  // Shoelace area and centroid in double precision.
  double a2 = 0, cx = 0, cy = 0;
  for (size_t i = 0; i < outline_mm.size(); ++i) {
    const cv::Point2d p = outline_mm[i] - origin;
    const cv::Point2d q = outline_mm[(i + 1) % outline_mm.size()] - origin;
    const double cross = p.x * q.y - q.x * p.y;
    a2 += cross;
    cx += (p.x + q.x) * cross;
    cy += (p.y + q.y) * cross;
  }
  m.area_mm2 = std::abs(a2) / 2.0;
  m.centroid_mm = std::abs(a2) > 1e-12 ? origin + cv::Point2d(cx / (3.0 * a2), cy / (3.0 * a2))
                                       : origin;

  std::vector<cv::Point2f> hull;
  cv::convexHull(pts, hull);
  double best = 0;
  for (size_t i = 0; i < hull.size(); ++i)
    for (size_t j = i + 1; j < hull.size(); ++j) best = std::max(best, cv::norm(hull[i] - hull[j]));
  m.max_feret_mm = best;
  return m;
}

}  // namespace camruler
