// How far a convex solid's image is from an observed silhouette: the residuals shared by the
// cuboid and cylinder fits. A convex solid is the convex hull of a few 3D points (a cuboid's
// corners, a cylinder's two rims), so its image is the convex hull of their projections.
#pragma once

#include "camruler/solid/posed_camera.h"

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::solid {

// Convex hull of the projected points (undistorted px); false when one lies behind the camera.
bool projected_hull(const PosedCamera& camera, const std::vector<cv::Point3d>& points_up,
                    std::vector<cv::Point2f>& hull);

struct SilhouetteResidualOptions {
  // A residual counts at most this many pixels (a robust loss against a shadow or a neighbour
  // left in the silhouette); 0: not capped.
  double cap_px = 0;
};

// Appends: the signed distance of every sampled observed point to the model's hull, then the
// weighted distance of each hull vertex to the observed polygon (padded with zeros to
// `vertex_slots`, so that the residual vector's length does not change with the view).
void append_silhouette_residuals(const std::vector<cv::Point2f>& model_hull,
                                 const std::vector<cv::Point2f>& sampled_observed,
                                 const std::vector<cv::Point2f>& observed_polygon,
                                 size_t vertex_slots, const SilhouetteResidualOptions& options,
                                 std::vector<double>& r);

// At most `max_count` elements, evenly spaced.
template <typename T>
std::vector<T> evenly_sampled(const std::vector<T>& v, int max_count) {
  if (int(v.size()) <= max_count) return v;
  std::vector<T> out;
  const double step = double(v.size()) / max_count;
  for (int k = 0; k < max_count; ++k) out.push_back(v[size_t(k * step)]);
  return out;
}

}  // namespace camruler::solid
