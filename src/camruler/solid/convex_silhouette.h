// How far a convex solid's image is from an observed silhouette: the residuals shared by the
// cuboid and cylinder fits. A convex solid is the convex hull of a few 3D points (a cuboid's
// corners, a cylinder's two rims), so its image is the convex hull of their projections.
#pragma once

#include "camruler/solid/posed_camera.h"
#include "camruler/solid/silhouette_distance.h"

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

// Signed distance of `p` to a convex polygon (positive inside, as cv::pointPolygonTest).
double signed_distance_to_convex(const std::vector<cv::Point2f>& convex, const cv::Point2f& p);

// Appends: the signed distance of every sampled observed point to the model's hull, then the
// weighted distance of each hull vertex to the observed silhouette (padded with zeros to
// `vertex_slots`, so that the residual vector's length does not change with the view).
void append_silhouette_residuals(const std::vector<cv::Point2f>& model_hull,
                                 const std::vector<cv::Point2f>& sampled_observed,
                                 const SilhouetteDistance& observed, size_t vertex_slots,
                                 const SilhouetteResidualOptions& options, std::vector<double>& r);

// An observed silhouette as the fits read it: its outline with the lens distortion removed,
// evenly sampled, and the signed distance to the whole outline.
struct ObservedSilhouette {
  std::vector<cv::Point2f> sampled;  // undistorted px
  SilhouetteDistance distance;
};

// `outline_px`: the silhouette in the photo (distorted px); at most `max_samples` sampled points.
ObservedSilhouette observe_silhouette(const PosedCamera& camera,
                                      const std::vector<cv::Point2f>& outline_px, int max_samples);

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
