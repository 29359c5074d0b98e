// Signed distance to an observed silhouette, sampled once on a grid over it and read by bilinear
// interpolation: what the solid fits ask for every model vertex at every step, in constant time
// instead of a walk along the whole outline.
//
// Near the outline (within a few cells) each node knows its nearest segment, and a point between
// such nodes gets its exact distance to the nearest of theirs (also at corners, where the
// distance is not linear); further away the grid holds a Euclidean distance transform of the
// filled outline, within about a cell, read by bilinear interpolation. Beyond the grid the distance
// grows with the distance to the grid's border (points there are outside the silhouette).
//
//   const SilhouetteDistance field(outline_px, 20.0);
//   double d = field.at(vertex);   // > 0 inside, < 0 outside (as cv::pointPolygonTest)
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler::solid {

class SilhouetteDistance {
 public:
  SilhouetteDistance() = default;
  // `outline`: the silhouette's closed polygon (px); the grid covers its bounding box widened by
  // `margin_px` on every side, with at most `max_cells` nodes (coarser cells beyond that).
  SilhouetteDistance(const std::vector<cv::Point2f>& outline, double margin_px,
                     int max_cells = 1 << 20);

  bool empty() const { return field_.empty(); }
  // Signed distance (px) of `p` to the outline: positive inside, negative outside.
  double at(const cv::Point2f& p) const;

 private:
  // The exact signed distance near the outline, from the segments nearest to the four nodes
  // around p (whose top-left is x0, y0); nullopt away from it. Where a vertex is nearest, the
  // sign is the interpolated field's.
  std::optional<double> exact_near_outline(const cv::Point2d& p, int x0, int y0,
                                           double interpolated) const;

  cv::Mat1f field_;                   // signed distance at each node, px
  cv::Mat1i nearest_segment_;         // near the outline: the segment nearest to each node, else -1
  std::vector<cv::Point2d> outline_;  // px
  double inward_ = 1;                 // orientation: the inside's side of every segment
  cv::Point2d origin_;
  double cell_px_ = 1;
};

}  // namespace camruler::solid
