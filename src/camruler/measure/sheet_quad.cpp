#include "camruler/measure/sheet_quad.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <vector>

namespace camruler::measure {

double quad_signed_area(const ImageQuad& q) {
  double a = 0;
  for (int i = 0; i < 4; ++i) a += q[i].x * q[(i + 1) % 4].y - q[(i + 1) % 4].x * q[i].y;
  return a / 2.0;
}

bool quad_is_convex(const ImageQuad& q) {
  int sign = 0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d a = q[(i + 1) % 4] - q[i], b = q[(i + 2) % 4] - q[(i + 1) % 4];
    const double cross = a.x * b.y - a.y * b.x;
    if (cross == 0) return false;
    const int s = cross > 0 ? 1 : -1;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return true;
}

ImageQuad clockwise(const ImageQuad& q) {
  if (quad_signed_area(q) >= 0) return q;
  return {q[0], q[3], q[2], q[1]};
}

cv::Point2d quad_centre(const ImageQuad& q) {
  return (q[0] + q[1] + q[2] + q[3]) * 0.25;
}

double max_corner_distance(const ImageQuad& a, const ImageQuad& b) {
  double worst = 0;
  for (const auto& p : a) {
    double best = 1e300;
    for (const auto& r : b) best = std::min(best, cv::norm(p - r));
    worst = std::max(worst, best);
  }
  return worst;
}

double quad_diagonal(const ImageQuad& q) {
  return std::max(cv::norm(q[2] - q[0]), cv::norm(q[3] - q[1]));
}

bool quads_overlap(const ImageQuad& a, const ImageQuad& b) {
  auto centre_inside = [](const ImageQuad& outer, const ImageQuad& inner) {
    const std::vector<cv::Point2f> poly(outer.begin(), outer.end());
    return cv::pointPolygonTest(poly, cv::Point2f(quad_centre(inner)), false) >= 0;
  };
  return centre_inside(a, b) || centre_inside(b, a);
}

bool quad_inside_image(const ImageQuad& q, const cv::Size& size, double margin_px) {
  return std::all_of(q.begin(), q.end(), [&](const cv::Point2d& p) {
    return p.x >= -margin_px && p.y >= -margin_px && p.x <= size.width - 1 + margin_px &&
           p.y <= size.height - 1 + margin_px;
  });
}

}  // namespace camruler::measure
