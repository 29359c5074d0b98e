#include "camruler/eval/silhouette_match.h"

#include <limits>

namespace camruler::eval {

bool polygon_contains(const std::vector<cv::Point2d>& polygon, const cv::Point2d& point) {
  const size_t n = polygon.size();
  if (n < 3) return false;
  bool inside = false;
  for (size_t i = 0; i < n; ++i) {
    const cv::Point2d& a = polygon[i];
    const cv::Point2d& b = polygon[(i + 1) % n];
    if ((a.y > point.y) != (b.y > point.y) &&
        point.x < (b.x - a.x) * (point.y - a.y) / (b.y - a.y) + a.x)
      inside = !inside;
  }
  return inside;
}

cv::Point2d vertex_centroid(const std::vector<cv::Point2d>& polygon) {
  cv::Point2d sum(0, 0);
  for (const auto& p : polygon) sum += p;
  return polygon.empty() ? sum : sum * (1.0 / double(polygon.size()));
}

std::vector<int> match_to_silhouettes(const std::vector<cv::Point2d>& points,
                                      const std::vector<std::vector<cv::Point2d>>& silhouettes) {
  std::vector<int> owner(points.size(), -1);
  for (size_t p = 0; p < points.size(); ++p) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t s = 0; s < silhouettes.size(); ++s) {
      if (!polygon_contains(silhouettes[s], points[p])) continue;
      const double d = cv::norm(points[p] - vertex_centroid(silhouettes[s]));
      if (d < best) {
        best = d;
        owner[p] = int(s);
      }
    }
  }
  return owner;
}

}  // namespace camruler::eval
