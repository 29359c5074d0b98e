// An upright 3D box fitted to an object's triangulated points: a rectangle round the points'
// projection onto the ground plane, turned to the direction whose sides the points hug most
// closely (the closeness criterion of L-shape fitting, robust to depth noise), with its sides at
// the 3% and 97% quantiles of the points along each direction widened to the full extent an
// even spread would have (a few stray points do not stretch it), and the points' extent along
// the vertical, from the ground when the ground under the object is known.
//
// A camera sees at most two sides of a box: the side across the line of sight is the width, the
// other the depth. When only one side shows (a box seen face-on), the depth is not observed:
// depth_observed is false and depth_mm is only the thickness of what shows.
//
//   FittedBox3d b = fit_upright_box(points, up, ground_level);
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler::stereo {

struct FittedBox3d {
  cv::Vec3d center_mm;  // left (rectified) camera frame: x right, y down, z forward
  // The width axis's angle about the vertical, from the camera's x axis (projected onto the
  // ground) towards its forward direction, in (-90, 90].
  double yaw_deg = 0;
  double width_mm = 0, height_mm = 0, depth_mm = 0;
  cv::Vec3d up;          // unit vertical, camera frame
  cv::Vec3d width_axis;  // unit, horizontal
  bool depth_observed = false;
  bool height_from_ground = false;  // the bottom is the ground plane under the object
  int points = 0;                   // points the box was fitted to
};

// points: camera frame, mm (at least 10). up: unit vertical. ground_level: up . p on the ground
// under the object (nullopt: not known, the bottom is the points' lowest 1%). depth_noise_mm:
// the depth uncertainty at the object's distance, below which a thickness is not a side.
std::optional<FittedBox3d> fit_upright_box(const std::vector<cv::Point3f>& points,
                                           const cv::Vec3d& up, std::optional<double> ground_level,
                                           double depth_noise_mm);

}  // namespace camruler::stereo
