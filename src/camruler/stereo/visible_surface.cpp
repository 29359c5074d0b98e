#include "camruler/stereo/visible_surface.h"

#include <algorithm>
#include <cmath>

namespace camruler::stereo {

std::optional<double> ray_entry_depth(const UprightBox& box, const cv::Vec3d& dir) {
  // Into the box frame (rotation by -yaw about y): x along the length, y down, z along the
  // width, origin at the bottom centre. The ray starts at the camera centre.
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  auto to_box = [&](const cv::Vec3d& v) {
    return cv::Vec3d(c * v[0] - s * v[2], v[1], s * v[0] + c * v[2]);
  };
  const cv::Vec3d origin = to_box(-box.bottom_centre_in_camera), d = to_box(dir);
  const cv::Vec3d lo(-box.length / 2, -box.height, -box.width / 2);
  const cv::Vec3d hi(box.length / 2, 0, box.width / 2);
  // Slab test on the ray t * dir: since dir has z = 1 in the camera, t is the camera depth.
  double t0 = 0, t1 = 1e300;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (origin[k] < lo[k] || origin[k] > hi[k]) return std::nullopt;
      continue;
    }
    double a = (lo[k] - origin[k]) / d[k], b = (hi[k] - origin[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::nullopt;
  }
  if (!(t0 > 0)) return std::nullopt;  // behind, or the camera inside the box
  return t0;
}

VisibleSurface visible_surface_depth(const std::vector<UprightBox>& boxes, size_t self,
                                     const cv::Rect2d& box_in_image, double fx, double fy,
                                     double cx, double cy, const VisibleSurfaceOptions& options) {
  VisibleSurface out;
  std::vector<double> first, all;
  const int n = std::max(1, options.grid);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = box_in_image.x + (i + 0.5) * box_in_image.width / n;
      const double v = box_in_image.y + (j + 0.5) * box_in_image.height / n;
      const cv::Vec3d dir((u - cx) / fx, (v - cy) / fy, 1.0);
      const auto own = ray_entry_depth(boxes[self], dir);
      if (!own) continue;
      ++out.rays_hit;
      all.push_back(*own);
      bool occluded = false;
      for (size_t k = 0; k < boxes.size() && !occluded; ++k)
        if (k != self)
          if (const auto other = ray_entry_depth(boxes[k], dir)) occluded = *other < *own;
      if (occluded)
        ++out.rays_occluded;
      else
        first.push_back(*own);
    }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t m = v.size();
    return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
  };
  if (int(first.size()) >= options.min_rays) {
    out.depth = median(first);
  } else if (int(all.size()) >= options.min_rays) {
    out.hidden = true;
    out.depth = median(all);
  }
  return out;
}

}  // namespace camruler::stereo
