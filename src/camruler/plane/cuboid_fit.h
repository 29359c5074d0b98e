// Beyond M-Calib: with the camera's pose on the plane, fit a cuboid (footprint centre, yaw,
// length, width, height) to an object's silhouette and to its top-face edge E_u, giving the
// centre, the size and the height of a box from one image.
//
// Model: the cuboid's image silhouette is the convex hull of its eight projected corners. The
// residuals are the distances of the observed silhouette's points to that hull (signed), of the
// hull's corners to the observed silhouette, and of E_u's points to the projected top face;
// Levenberg-Marquardt with a numeric Jacobian, from a few starts, keeps the lowest cost.
#pragma once

#include "camruler/plane/board_calibration.h"

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace camruler::plane {

struct Cuboid {
  cv::Point2d center_in_plane;  // footprint centre, plane mm
  double yaw_rad = 0;           // length axis from the plane's x axis, [0, pi)
  double length_mm = 0, width_mm = 0, height_mm = 0;  // length >= width
};

// Corners in the plane frame: bottom 0..3, then top 4..7 (z = height towards the camera).
std::array<cv::Point3d, 8> cuboid_corners(const Cuboid& cuboid);

struct CuboidFitOptions {
  int max_iterations = 60;
  double edge_weight = 0.7;  // weight of the top-face edge residuals against the silhouette's
  int max_silhouette_points = 160;
  int max_edge_points = 80;
  double reliable_rms_px = 1.5;  // above this the fit is marked unreliable
};

struct CuboidFitReport {
  std::optional<Cuboid> cuboid;
  double rms_px = 0;
  bool reliable = false;
  std::string reason;
};

// `silhouette` and `upper_edge` in image pixels; `starts` are initial guesses (at least one).
// Needs calibration.pose.
CuboidFitReport fit_cuboid(const PlaneCalibration& calibration,
                           const std::vector<cv::Point>& silhouette,
                           const std::vector<cv::Point2d>& upper_edge,
                           const std::vector<Cuboid>& starts, const CuboidFitOptions& options);

// Image silhouette of a cuboid (convex hull of its projected corners), undistorted pixels.
std::vector<cv::Point2f> project_cuboid_hull(const PlaneCalibration& calibration,
                                             const Cuboid& cuboid);

}  // namespace camruler::plane
