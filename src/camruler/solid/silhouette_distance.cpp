#include "camruler/solid/silhouette_distance.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace camruler::solid {

namespace {

// How far from the outline (in cells) the exact segment distances replace the transform's.
constexpr int kExactBandCells = 6;

double polygon_area_sign(const std::vector<cv::Point2d>& polygon) {
  double area = 0;
  for (size_t k = 0; k < polygon.size(); ++k) {
    const cv::Point2d& a = polygon[k];
    const cv::Point2d& b = polygon[(k + 1) % polygon.size()];
    area += a.x * b.y - a.y * b.x;
  }
  return area >= 0 ? 1.0 : -1.0;
}

// Distance transform of the filled polygon (grid units): positive inside, negative outside, the
// outline half-way between the last node in and the first node out.
cv::Mat1f transform_distance(const std::vector<cv::Point2d>& polygon, cv::Size size) {
  constexpr int kShift = 8;
  std::vector<cv::Point> fixed;
  for (const cv::Point2d& p : polygon)
    fixed.emplace_back(int(std::lround(p.x * (1 << kShift))),
                       int(std::lround(p.y * (1 << kShift))));
  cv::Mat1b inside = cv::Mat1b::zeros(size);
  cv::fillPoly(inside, std::vector<std::vector<cv::Point>>{fixed}, cv::Scalar(255), cv::LINE_8,
               kShift);
  cv::Mat1b outside;
  cv::bitwise_not(inside, outside);
  cv::Mat1f depth, reach;
  cv::distanceTransform(inside, depth, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::distanceTransform(outside, reach, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::Mat1f field(size);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      field(y, x) = inside(y, x) ? depth(y, x) - 0.5f : 0.5f - reach(y, x);
  return field;
}

// Replaces the nodes near the outline by their exact distance to its nearest segment; the sign
// comes from the segment's side where the nearest point is inside the segment, else from the
// transform (at a vertex, whose side the segments do not tell). Returns each node's nearest
// segment (-1 beyond the band).
cv::Mat1i refine_near_outline(const std::vector<cv::Point2d>& polygon, double inward,
                              cv::Mat1f& field) {
  cv::Mat1f best(field.size(), std::numeric_limits<float>::max());
  cv::Mat1i nearest(field.size(), -1);
  cv::Mat1f value = field.clone();
  for (size_t k = 0; k < polygon.size(); ++k) {
    const cv::Point2d a = polygon[k], b = polygon[(k + 1) % polygon.size()];
    const cv::Point2d ab = b - a;
    const double len2 = ab.dot(ab);
    const int x0 = std::max(0, int(std::floor(std::min(a.x, b.x))) - kExactBandCells);
    const int x1 = std::min(field.cols - 1, int(std::ceil(std::max(a.x, b.x))) + kExactBandCells);
    const int y0 = std::max(0, int(std::floor(std::min(a.y, b.y))) - kExactBandCells);
    const int y1 = std::min(field.rows - 1, int(std::ceil(std::max(a.y, b.y))) + kExactBandCells);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const cv::Point2d p(x, y);
        const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        const cv::Point2d d = p - (a + t * ab);
        const double dist = std::sqrt(d.dot(d));
        // Only within the band is the nearest segment sure to have been visited.
        if (dist > kExactBandCells || dist >= best(y, x)) continue;
        best(y, x) = float(dist);
        nearest(y, x) = int(k);
        const bool interior = t > 0 && t < 1;
        const double side = ab.x * (p - a).y - ab.y * (p - a).x;
        const double sign =
            interior ? (side * inward >= 0 ? 1.0 : -1.0) : (field(y, x) >= 0 ? 1.0 : -1.0);
        value(y, x) = float(sign * dist);
      }
  }
  field = value;
  return nearest;
}

}  // namespace

SilhouetteDistance::SilhouetteDistance(const std::vector<cv::Point2f>& outline, double margin_px,
                                       int max_cells) {
  if (outline.size() < 3) return;
  const cv::Rect2f box = cv::boundingRect(outline);
  const double margin = std::max(2.0, margin_px);
  const double width = box.width + 2 * margin, height = box.height + 2 * margin;
  cell_px_ = std::max(1.0, std::sqrt(width * height / std::max(1, max_cells)));
  origin_ = cv::Point2d(box.x - margin, box.y - margin);
  const cv::Size size(int(std::ceil(width / cell_px_)) + 1, int(std::ceil(height / cell_px_)) + 1);
  std::vector<cv::Point2d> polygon;
  for (const cv::Point2f& p : outline)
    polygon.push_back((cv::Point2d(p) - origin_) * (1.0 / cell_px_));
  field_ = transform_distance(polygon, size);
  inward_ = polygon_area_sign(polygon);
  nearest_segment_ = refine_near_outline(polygon, inward_, field_);
  field_ *= float(cell_px_);
  for (const cv::Point2f& p : outline) outline_.emplace_back(p);
}

std::optional<double> SilhouetteDistance::exact_near_outline(const cv::Point2d& p, int x0, int y0,
                                                             double interpolated) const {
  int segments[4];
  for (int k = 0; k < 4; ++k) {
    segments[k] = nearest_segment_(y0 + k / 2, x0 + k % 2);
    if (segments[k] < 0) return std::nullopt;
  }
  double best = 1e300, sign = 0;
  for (int k = 0; k < 4; ++k) {
    const size_t i = size_t(segments[k]);
    const cv::Point2d a = outline_[i], b = outline_[(i + 1) % outline_.size()];
    const cv::Point2d ab = b - a, ap = p - a;
    const double len2 = ab.dot(ab);
    const double t = len2 > 0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
    const cv::Point2d d = ap - t * ab;
    const double dist = std::sqrt(d.dot(d));
    if (dist >= best) continue;
    best = dist;
    sign = t > 0 && t < 1 ? ((ab.x * ap.y - ab.y * ap.x) * inward_ >= 0 ? 1 : -1) : 0;
  }
  if (sign == 0) sign = interpolated >= 0 ? 1 : -1;  // nearest a vertex: no side to read
  return sign * best;
}

double SilhouetteDistance::at(const cv::Point2f& p) const {
  if (field_.empty()) return 0;
  const double gx = (p.x - origin_.x) / cell_px_, gy = (p.y - origin_.y) / cell_px_;
  const double cx = std::clamp(gx, 0.0, double(field_.cols - 1));
  const double cy = std::clamp(gy, 0.0, double(field_.rows - 1));
  const int x0 = std::min(int(cx), field_.cols - 2), y0 = std::min(int(cy), field_.rows - 2);
  const double fx = cx - x0, fy = cy - y0;
  const double v = (1 - fy) * ((1 - fx) * field_(y0, x0) + fx * field_(y0, x0 + 1)) +
                   fy * ((1 - fx) * field_(y0 + 1, x0) + fx * field_(y0 + 1, x0 + 1));
  if (cx == gx && cy == gy)
    if (const auto exact = exact_near_outline(cv::Point2d(p), x0, y0, v)) return *exact;
  // Beyond the grid the point is outside: further out by its distance to the grid.
  return v - std::hypot(gx - cx, gy - cy) * cell_px_;
}

}  // namespace camruler::solid
