// The true distance of a detected object, for evaluation: the depth of what the camera sees of
// it. A labelled 3D box's centre lies up to half a car length behind the surface a stereo match
// can measure, so the truth is the median depth where rays through the object's 2D box first
// hit its 3D box. A ray that hits another labelled box first (an occluder in front) does not
// count: those pixels show the occluder, not this object.
//
//   VisibleSurface s = visible_surface_depth(boxes, i, box_in_image, intrinsics, centre_in_box);
//
// Frames: box_in_camera is in the camera frame of the image the 2D box is drawn in (x right,
// y down, z forward, metres or any unit); depths are z in that frame, in the same unit.
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler::stereo {

// An upright 3D box (KITTI's object label): bottom-face centre, size, and yaw about the
// camera's y axis (KITTI's rotation_y: 0 when the length runs along the camera's x axis).
struct UprightBox {
  cv::Vec3d bottom_centre_in_camera;
  double height = 0, width = 0, length = 0;
  double yaw = 0;
};

// Depth (camera z) where the ray from the camera centre along direction_in_camera (z = 1) enters
// the box; nullopt when it misses or the box lies behind.
std::optional<double> ray_entry_depth(const UprightBox& box, const cv::Vec3d& direction_in_camera);

struct VisibleSurfaceOptions {
  int grid = 24;  // rays through a grid x grid lattice of the 2D box
  int min_rays = 4;
};

struct VisibleSurface {
  std::optional<double> depth;  // median entry depth of the rays that see this box first
  int rays_hit = 0;             // rays through the 2D box that hit this box at all
  int rays_occluded = 0;        // ... of which another box is hit first
  // True when fewer than min_rays see this box first: depth is then the median over all rays
  // that hit it (the labels say it is hidden; its hidden surface is the best truth there is).
  bool hidden = false;
};

// fx, fy, cx, cy: the image's pinhole intrinsics. boxes: every labelled box of the frame (index
// `self` is the object).
VisibleSurface visible_surface_depth(const std::vector<UprightBox>& boxes, size_t self,
                                     const cv::Rect2d& box_in_image, double fx, double fy,
                                     double cx, double cy,
                                     const VisibleSurfaceOptions& options = {});

}  // namespace camruler::stereo
