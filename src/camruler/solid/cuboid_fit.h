// A cuboid (footprint centre, yaw, length, width, height) standing on a plane, fitted to an
// object's silhouette and to its top-face edge E_u with the camera's pose on the plane: the
// centre, the size and the height of a box from one image.
//
// Model: the cuboid's image silhouette is the convex hull of its eight projected corners. The
// residuals are the distances of the observed silhouette's points to that hull (signed), of the
// hull's corners to the observed silhouette, and of E_u's points to the projected top face;
// Levenberg-Marquardt with a numeric Jacobian, from a few starts, keeps the lowest cost.
//
//   CuboidFitReport fit = fit_cuboid(camera, silhouette_px, upper_edge_px, starts, {});
//   if (fit.cuboid && fit.reliable) use(fit.cuboid->height_mm);
#pragma once

#include "camruler/solid/convex_silhouette.h"
#include "camruler/solid/posed_camera.h"

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace camruler::solid {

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
  double cap_px = 0;             // robust cap on each residual (px); 0: plain least squares
};

struct CuboidFitReport {
  std::optional<Cuboid> cuboid;
  double rms_px = 0;             // of all residuals at the fit (capped as in the options)
  double silhouette_rms_px = 0;  // of the silhouette's alone (no top-face edge)
  bool reliable = false;
  std::string reason;
};

// `silhouette` and `upper_edge` in image pixels (distorted, as in the photo); `starts` are
// initial guesses (at least one).
CuboidFitReport fit_cuboid(const PosedCamera& camera, const std::vector<cv::Point2f>& silhouette,
                           const std::vector<cv::Point2d>& upper_edge,
                           const std::vector<Cuboid>& starts, const CuboidFitOptions& options);

// The same, with the silhouette prepared once for several fits (`options.max_silhouette_points`
// is then the caller's).
CuboidFitReport fit_cuboid(const PosedCamera& camera, const ObservedSilhouette& silhouette,
                           const std::vector<cv::Point2d>& upper_edge,
                           const std::vector<Cuboid>& starts, const CuboidFitOptions& options);

// Image silhouette of a cuboid (convex hull of its projected corners), undistorted pixels; empty
// when a corner lies behind the camera.
std::vector<cv::Point2f> project_cuboid_hull(const PosedCamera& camera, const Cuboid& cuboid);

}  // namespace camruler::solid
