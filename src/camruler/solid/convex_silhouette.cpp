#include "camruler/solid/convex_silhouette.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler::solid {

bool projected_hull(const PosedCamera& camera, const std::vector<cv::Point3d>& points_up,
                    std::vector<cv::Point2f>& hull) {
  std::vector<cv::Point2f> pts;
  pts.reserve(points_up.size());
  for (const cv::Point3d& p : points_up) {
    const auto q = camera.project(p);
    if (!q) return false;
    pts.emplace_back(float(q->x), float(q->y));
  }
  cv::convexHull(pts, hull);
  return true;
}

void append_silhouette_residuals(const std::vector<cv::Point2f>& hull,
                                 const std::vector<cv::Point2f>& silhouette,
                                 const std::vector<cv::Point2f>& observed_polygon,
                                 size_t vertex_slots, const SilhouetteResidualOptions& options,
                                 std::vector<double>& r) {
  const auto capped = [&](double v) {
    if (options.cap_px <= 0) return v;
    return std::clamp(v, -options.cap_px, options.cap_px);
  };
  for (const cv::Point2f& p : silhouette) r.push_back(capped(cv::pointPolygonTest(hull, p, true)));
  // The vertices weigh as much together whatever their number (a cuboid has at most eight).
  const double vertex_weight =
      std::sqrt(double(silhouette.size()) / double(std::max<size_t>(8, vertex_slots))) * 0.5;
  size_t used = 0;
  for (const cv::Point2f& v : hull) {
    if (used++ >= vertex_slots) break;
    r.push_back(vertex_weight * capped(cv::pointPolygonTest(observed_polygon, v, true)));
  }
  for (size_t k = hull.size(); k < vertex_slots; ++k) r.push_back(0);
}

}  // namespace camruler::solid
