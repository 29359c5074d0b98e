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

namespace {

// A convex polygon's edges, prepared once for the distances of many points.
class ConvexEdges {
 public:
  explicit ConvexEdges(const std::vector<cv::Point2f>& convex) {
    double area = 0;
    for (size_t k = 0; k < convex.size(); ++k) {
      const cv::Point2d a = convex[k], b = convex[(k + 1) % convex.size()];
      area += a.x * b.y - a.y * b.x;
    }
    const double inward = area >= 0 ? 1.0 : -1.0;
    for (size_t k = 0; k < convex.size(); ++k) {
      const cv::Point2d a = convex[k], b = convex[(k + 1) % convex.size()];
      const cv::Point2d ab = b - a;
      const double length = std::sqrt(ab.dot(ab));
      if (length < 1e-12) continue;
      const cv::Point2d along = ab * (1.0 / length);
      edges_.push_back({a, along, cv::Point2d(-along.y, along.x) * inward, length});
    }
  }

  // Inside, the distance to a convex polygon is the least distance to its sides' lines; outside,
  // the least distance to the segments the point lies beyond.
  double signed_distance(const cv::Point2d& p) const {
    double depth = 1e300;
    for (const Edge& e : edges_) depth = std::min(depth, e.normal.dot(p - e.from));
    if (depth >= 0) return edges_.empty() ? 0 : depth;
    double nearest2 = 1e300;
    for (const Edge& e : edges_) {
      const cv::Point2d ap = p - e.from;
      if (e.normal.dot(ap) >= 0) continue;
      const double t = std::clamp(e.along.dot(ap), 0.0, e.length);
      const cv::Point2d d = ap - t * e.along;
      nearest2 = std::min(nearest2, d.dot(d));
    }
    return -std::sqrt(nearest2);
  }

 private:
  struct Edge {
    cv::Point2d from, along, normal;  // unit direction, unit inward normal
    double length;
  };
  std::vector<Edge> edges_;
};

}  // namespace

double signed_distance_to_convex(const std::vector<cv::Point2f>& convex, const cv::Point2f& p) {
  if (convex.size() < 3) return convex.empty() ? 0 : -cv::norm(p - convex.front());
  return ConvexEdges(convex).signed_distance(p);
}

void append_silhouette_residuals(const std::vector<cv::Point2f>& hull,
                                 const std::vector<cv::Point2f>& silhouette,
                                 const SilhouetteDistance& observed, size_t vertex_slots,
                                 const SilhouetteResidualOptions& options, std::vector<double>& r) {
  const auto capped = [&](double v) {
    if (options.cap_px <= 0) return v;
    return std::clamp(v, -options.cap_px, options.cap_px);
  };
  const ConvexEdges edges(hull);
  for (const cv::Point2f& p : silhouette) r.push_back(capped(edges.signed_distance(p)));
  // The vertices weigh as much together whatever their number (a cuboid has at most eight).
  const double vertex_weight =
      std::sqrt(double(silhouette.size()) / double(std::max<size_t>(8, vertex_slots))) * 0.5;
  size_t used = 0;
  for (const cv::Point2f& v : hull) {
    if (used++ >= vertex_slots) break;
    r.push_back(vertex_weight * capped(observed.at(v)));
  }
  for (size_t k = hull.size(); k < vertex_slots; ++k) r.push_back(0);
}

ObservedSilhouette observe_silhouette(const PosedCamera& camera,
                                      const std::vector<cv::Point2f>& outline_px, int max_samples) {
  ObservedSilhouette o;
  const std::vector<cv::Point2f> outline = undistorted(camera, outline_px);
  if (outline.size() < 3) return o;
  o.sampled = evenly_sampled(outline, max_samples);
  // The model's vertices wander off the silhouette while a fit starts; a quarter of its size
  // around it keeps them on the grid, beyond which the distance is extrapolated.
  const cv::Rect2f box = cv::boundingRect(outline);
  const double margin = 8 + 0.25 * std::hypot(box.width, box.height);
  o.distance = SilhouetteDistance(outline, margin, 1 << 18);
  return o;
}

}  // namespace camruler::solid
