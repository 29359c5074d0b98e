#include "camruler/plane/edge_shift.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <numeric>

namespace camruler::plane {
namespace {

// Exact nearest-point queries on a uniform grid of buckets (the edges hold a few hundred to a
// few thousand points; a k-d tree buys nothing at that size).
class NearestIndex {
 public:
  explicit NearestIndex(const std::vector<cv::Point2d>& points) : points_(points) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const cv::Point2d& p : points) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x),
      y1 = std::max(y1, p.y);
    }
    origin_ = {x0, y0};
    const double area = std::max(1.0, (x1 - x0) * (y1 - y0));
    cell_ = std::max(1.0, std::sqrt(area / std::max<size_t>(1, points.size())) * 2.0);
    nx_ = std::max(1, int((x1 - x0) / cell_) + 1);
    ny_ = std::max(1, int((y1 - y0) / cell_) + 1);
    start_.assign(size_t(nx_ * ny_) + 1, 0);
    std::vector<int> cell_of(points.size());
    for (size_t k = 0; k < points.size(); ++k) {
      cell_of[k] = cell_index(points[k]);
      ++start_[size_t(cell_of[k]) + 1];
    }
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    order_.resize(points.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t k = 0; k < points.size(); ++k) order_[size_t(fill[size_t(cell_of[k])]++)] = int(k);
  }

  // Index of and distance to the nearest point.
  std::pair<size_t, double> nearest(const cv::Point2d& q) const {
    const int cx = std::clamp(int((q.x - origin_.x) / cell_), 0, nx_ - 1);
    const int cy = std::clamp(int((q.y - origin_.y) / cell_), 0, ny_ - 1);
    double best2 = std::numeric_limits<double>::infinity();
    size_t best = 0;
    for (int ring = 0;; ++ring) {
      for (int y = cy - ring; y <= cy + ring; ++y) {
        if (y < 0 || y >= ny_) continue;
        const bool edge_row = (y == cy - ring || y == cy + ring);
        for (int x = cx - ring; x <= cx + ring; x += (edge_row ? 1 : 2 * ring)) {
          if (x >= 0 && x < nx_) {
            const int c = y * nx_ + x;
            for (int k = start_[size_t(c)]; k < start_[size_t(c) + 1]; ++k) {
              const cv::Point2d d = points_[size_t(order_[size_t(k)])] - q;
              const double d2 = d.dot(d);
              if (d2 < best2) best2 = d2, best = size_t(order_[size_t(k)]);
            }
          }
          if (ring == 0) break;
        }
      }
      // Every point outside the searched square is further than the square's inner margin; a
      // side of the square at or past the grid's border has no points beyond it.
      const double inf = std::numeric_limits<double>::infinity();
      const double left = cx - ring <= 0 ? inf : q.x - (origin_.x + (cx - ring) * cell_);
      const double right = cx + ring >= nx_ - 1 ? inf : origin_.x + (cx + ring + 1) * cell_ - q.x;
      const double top = cy - ring <= 0 ? inf : q.y - (origin_.y + (cy - ring) * cell_);
      const double bottom = cy + ring >= ny_ - 1 ? inf : origin_.y + (cy + ring + 1) * cell_ - q.y;
      const double margin = std::min(std::min(left, right), std::min(top, bottom));
      const bool covers_all = margin == inf;
      if (covers_all || (best2 < inf && margin > 0 && margin * margin >= best2)) break;
    }
    return {best, std::sqrt(best2)};
  }

 private:
  int cell_index(const cv::Point2d& p) const {
    const int x = std::clamp(int((p.x - origin_.x) / cell_), 0, nx_ - 1);
    const int y = std::clamp(int((p.y - origin_.y) / cell_), 0, ny_ - 1);
    return y * nx_ + x;
  }
  const std::vector<cv::Point2d>& points_;
  cv::Point2d origin_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<int> start_, order_;
};

// Distances to a set of whole-pixel points, read from an exact Euclidean distance map over
// the points' box plus a margin (OpenCV's DIST_MASK_PRECISE is Felzenszwalb's exact transform);
// queries at whole pixels inside the map are look-ups, all others go to the exact index. Edges
// from masks are whole pixels, and so is every Algorithm 2 shift between them.
class DistanceMap {
 public:
  DistanceMap(const std::vector<cv::Point2d>& points, const NearestIndex& index) : index_(index) {
    for (const cv::Point2d& p : points)
      if (p.x != std::floor(p.x) || p.y != std::floor(p.y)) return;  // not whole pixels
    int x0 = INT_MAX, y0 = INT_MAX, x1 = INT_MIN, y1 = INT_MIN;
    for (const cv::Point2d& p : points) {
      x0 = std::min(x0, int(p.x)), y0 = std::min(y0, int(p.y));
      x1 = std::max(x1, int(p.x)), y1 = std::max(y1, int(p.y));
    }
    const int margin = 48;
    origin_ = {x0 - margin, y0 - margin};
    const cv::Size size(x1 - x0 + 1 + 2 * margin, y1 - y0 + 1 + 2 * margin);
    if (double(size.area()) > 16e6) return;  // far-apart points: the index alone
    cv::Mat raster(size, CV_8U, cv::Scalar(255));
    for (const cv::Point2d& p : points)
      raster.at<uint8_t>(int(p.y) - origin_.y, int(p.x) - origin_.x) = 0;
    cv::distanceTransform(raster, map_, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  }
  double distance(const cv::Point2d& q) const {
    if (!map_.empty() && q.x == std::floor(q.x) && q.y == std::floor(q.y)) {
      const int x = int(q.x) - origin_.x, y = int(q.y) - origin_.y;
      if (x >= 0 && y >= 0 && x < map_.cols && y < map_.rows) return map_.at<float>(y, x);
    }
    return index_.nearest(q).second;
  }

 private:
  const NearestIndex& index_;
  cv::Point origin_;
  cv::Mat map_;
};

}  // namespace

std::optional<EdgeShift> largest_min_distance_shift(const std::vector<cv::Point2d>& upper,
                                                    const std::vector<cv::Point2d>& lower) {
  if (upper.empty() || lower.empty()) return std::nullopt;
  const NearestIndex index(lower);
  // The paper's pseudo-code runs the inner loop over E_l with an index that is never reset, so
  // only the first E_u point would see all of E_l. What it means, and what this does: every
  // E_u point gets its own full search for its nearest E_l point.
  EdgeShift best;
  best.cost = -1;
  for (size_t i = 0; i < upper.size(); ++i) {
    const auto [j, d] = index.nearest(upper[i]);
    if (d > best.cost) best = {i, j, upper[i], lower[j], d};
  }
  return best;
}

double summed_nearest_distance(const std::vector<cv::Point2d>& points, const cv::Point2d& shift,
                               const std::vector<cv::Point2d>& targets) {
  if (targets.empty()) return std::numeric_limits<double>::infinity();
  const NearestIndex index(targets);
  double sum = 0;
  for (const cv::Point2d& p : points) sum += index.nearest(p + shift).second;
  return sum;
}

std::optional<EdgeShift> refine_shift(const std::vector<cv::Point2d>& upper,
                                      const std::vector<cv::Point2d>& lower,
                                      const EdgeShift& initial, int k) {
  if (upper.empty() || lower.empty() || initial.end_index >= lower.size()) return std::nullopt;
  // Candidate ends: the k points of E_l nearest to the initial end (the paper's "neighbouring
  // points"; by distance rather than by position along E_l, so E_l need not be ordered).
  std::vector<size_t> candidates(lower.size());
  std::iota(candidates.begin(), candidates.end(), size_t(0));
  const size_t count = k < 1 ? lower.size() : std::min(lower.size(), size_t(k));
  const cv::Point2d e0 = lower[initial.end_index];
  auto d2 = [&](size_t a) {
    const cv::Point2d d = lower[a] - e0;
    return d.dot(d);
  };
  std::nth_element(candidates.begin(), candidates.begin() + long(count) - 1, candidates.end(),
                   [&](size_t a, size_t b) { return d2(a) < d2(b); });
  candidates.resize(count);
  std::sort(candidates.begin(), candidates.end());
  const NearestIndex index(lower);
  const DistanceMap distance(lower, index);
  EdgeShift best = initial;
  best.cost = std::numeric_limits<double>::infinity();
  // Every candidate is scored (the result is the exact minimum; ties go to the lower E_l index),
  // but a sparse first pass finds a good bound so that most later sums stop early.
  auto score = [&](size_t c) {
    const cv::Point2d shift = lower[c] - initial.start;
    double sum = 0;
    for (const cv::Point2d& p : upper) {
      sum += distance.distance(p + shift);
      if (sum > best.cost) return;  // cannot win any more
    }
    if (sum < best.cost || (sum == best.cost && c < best.end_index)) {
      best.end_index = c;
      best.end = lower[c];
      best.cost = sum;
    }
  };
  const size_t stride = 8;
  for (size_t n = 0; n < candidates.size(); n += stride) score(candidates[n]);
  for (size_t n = 0; n < candidates.size(); ++n)
    if (n % stride != 0) score(candidates[n]);
  return best;
}

}  // namespace camruler::plane
