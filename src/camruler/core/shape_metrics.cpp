#include "camruler/core/shape_metrics.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler {
namespace {

struct MinAreaRectangle {
  double length = 0, width = 0, angle_deg = 0;
};

// Rotating calipers over the hull's edges. Shapes whose minimum-area rectangle is not unique
// (every triangle has three of equal area, one per side) would flip between them under
// noise, so near-ties (within 1 %) go to the longest rectangle: measurement and ground truth
// then agree on which one is meant.
MinAreaRectangle min_area_rectangle(const std::vector<cv::Point2f>& hull) {
  struct Option {
    double area, length, width, angle;
    bool long_edge;  // flush with a hull edge of at least a tenth of the perimeter
  };
  std::vector<Option> options;
  const size_t n = hull.size();
  double perimeter = 0;
  for (size_t i = 0; i < n; ++i) perimeter += cv::norm(hull[(i + 1) % n] - hull[i]);
  for (size_t i = 0; i < n; ++i) {
    const cv::Point2d e = cv::Point2d(hull[(i + 1) % n]) - cv::Point2d(hull[i]);
    const double len = std::hypot(e.x, e.y);
    if (len < 1e-9) continue;
    const cv::Point2d u = e / len, v(-u.y, u.x);
    double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
    for (const auto& p : hull) {
      const double a = u.x * p.x + u.y * p.y, b = v.x * p.x + v.y * p.y;
      u0 = std::min(u0, a), u1 = std::max(u1, a), v0 = std::min(v0, b), v1 = std::max(v1, b);
    }
    const double du = u1 - u0, dv = v1 - v0;
    const double angle = std::atan2(du >= dv ? u.y : v.y, du >= dv ? u.x : v.x) * 180.0 / CV_PI;
    options.push_back({du * dv, std::max(du, dv), std::min(du, dv), std::fmod(angle + 360.0, 180.0),
                       len >= 0.1 * perimeter});
  }
  MinAreaRectangle out;
  if (options.empty()) return out;
  double min_area = 1e300;
  for (const auto& o : options) min_area = std::min(min_area, o.area);
  // Distinct near-minimal rectangles flush with long sides (a triangle's three; blur rounds its
  // tips, which moves their areas by a few percent) go to the longest; otherwise, near-ties
  // within 1 % (noise on one flat side) do.
  double hull_area = 0;
  for (size_t i = 0; i < n; ++i)
    hull_area += double(hull[i].x) * hull[(i + 1) % n].y - double(hull[(i + 1) % n].x) * hull[i].y;
  hull_area = std::abs(hull_area) / 2;
  // Only triangle-like shapes (half of their rectangle) have distinct equal-area rectangles.
  const bool triangle_like = hull_area < 0.56 * min_area;
  const Option* best = nullptr;
  for (const auto& o : options)
    if (triangle_like && o.long_edge && o.area <= min_area * 1.06 &&
        (!best || o.length > best->length + 1e-9))
      best = &o;
  if (!best)
    for (const auto& o : options)
      if (o.area <= min_area * 1.01 + 1e-12 && (!best || o.length > best->length + 1e-9)) best = &o;
  out.length = best->length;
  out.width = best->width;
  out.angle_deg = best->angle;
  return out;
}

}  // namespace

ShapeMetrics compute_shape_metrics(const std::vector<cv::Point2d>& outline_mm) {
  ShapeMetrics m;
  if (outline_mm.size() < 3) return m;
  std::vector<cv::Point2f> pts(outline_mm.begin(), outline_mm.end());
  // Centre the points before the float conversion so that large coordinates keep precision.
  cv::Point2d origin = outline_mm.front();
  for (size_t i = 0; i < pts.size(); ++i) pts[i] = cv::Point2f(outline_mm[i] - origin);

  std::vector<cv::Point2f> hull;
  cv::convexHull(pts, hull);
  const MinAreaRectangle rect = min_area_rectangle(hull);
  m.length_mm = rect.length;
  m.width_mm = rect.width;
  m.angle_deg = rect.angle_deg;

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
  m.centroid_mm =
      std::abs(a2) > 1e-12 ? origin + cv::Point2d(cx / (3.0 * a2), cy / (3.0 * a2)) : origin;

  double best = 0;
  for (size_t i = 0; i < hull.size(); ++i)
    for (size_t j = i + 1; j < hull.size(); ++j) best = std::max(best, cv::norm(hull[i] - hull[j]));
  m.max_feret_mm = best;
  return m;
}

double polygon_area(const std::vector<cv::Point2d>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % p.size()];
    a += u.x * v.y - v.x * u.y;
  }
  return std::abs(a) / 2;
}

}  // namespace camruler
