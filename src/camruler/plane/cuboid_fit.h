// Beyond M-Calib: with the camera's pose on the plane, fit a cuboid (footprint centre, yaw,
// length, width, height) to an object's silhouette and to its top-face edge E_u, giving the
// centre, the size and the height of a box from one image. The fit itself is the solid layer's
// (solid/cuboid_fit.h, shared with `camruler measure`); this is its work-plane entry point.
#pragma once

#include "camruler/plane/board_calibration.h"
#include "camruler/solid/cuboid_fit.h"
#include "camruler/solid/posed_camera.h"

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace camruler::plane {

using Cuboid = solid::Cuboid;
using CuboidFitOptions = solid::CuboidFitOptions;
using CuboidFitReport = solid::CuboidFitReport;
using solid::cuboid_corners;

// The camera of a calibration with a pose, as the solid layer takes it.
solid::PosedCamera posed_camera_of(const PlaneCalibration& calibration);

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
