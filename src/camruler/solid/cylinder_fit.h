// Cylinders on a plane fitted to an object's silhouette with the camera's pose: standing (a can,
// a jar, a lid: axis along the plane's normal) and lying (a pen, a roll: axis in the plane, at the
// height of its radius). A cylinder is the convex hull of its two rims, so its image is the
// convex hull of the two projected rims: the silhouette's straight sides are the rims' common
// tangents and its ends are arcs of the rims' ellipses. Residuals as for the cuboid
// (convex_silhouette.h); Levenberg-Marquardt from a few starts.
//
//   auto fit = fit_standing_cylinder(camera, silhouette_px, {start}, {});
//   if (fit.cylinder) use(2 * fit.cylinder->radius_mm, fit.cylinder->height_mm);
#pragma once

#include "camruler/solid/convex_silhouette.h"
#include "camruler/solid/posed_camera.h"

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler::solid {

struct StandingCylinder {
  cv::Point2d center_in_plane;  // centre of the base disc, plane mm
  double radius_mm = 0, height_mm = 0;
};

struct LyingCylinder {
  cv::Point2d center_in_plane;  // centre of the footprint (below the axis' middle), plane mm
  double yaw_rad = 0;           // axis from the plane's x axis, [0, pi)
  double radius_mm = 0, length_mm = 0;
};

// The two rims as 3D points (plane frame, z = height): `per_rim` points each.
std::vector<cv::Point3d> rim_points(const StandingCylinder& cylinder, int per_rim);
std::vector<cv::Point3d> rim_points(const LyingCylinder& cylinder, int per_rim);

struct CylinderFitOptions {
  int max_iterations = 60;
  int max_silhouette_points = 160;
  int points_per_rim = 36;
  double cap_px = 0;  // robust cap on each residual (px); 0: plain least squares
};

template <typename Cylinder>
struct CylinderFitReport {
  std::optional<Cylinder> cylinder;
  double rms_px = 0;  // of the residuals at the fit (capped as in the options)
};

// `silhouette` in image pixels (distorted, as in the photo).
CylinderFitReport<StandingCylinder> fit_standing_cylinder(
    const PosedCamera& camera, const std::vector<cv::Point2f>& silhouette,
    const std::vector<StandingCylinder>& starts, const CylinderFitOptions& options);
CylinderFitReport<LyingCylinder> fit_lying_cylinder(const PosedCamera& camera,
                                                    const std::vector<cv::Point2f>& silhouette,
                                                    const std::vector<LyingCylinder>& starts,
                                                    const CylinderFitOptions& options);

// The same, with the silhouette prepared once for several fits (`options.max_silhouette_points`
// is then the caller's).
CylinderFitReport<StandingCylinder> fit_standing_cylinder(
    const PosedCamera& camera, const ObservedSilhouette& silhouette,
    const std::vector<StandingCylinder>& starts, const CylinderFitOptions& options);
CylinderFitReport<LyingCylinder> fit_lying_cylinder(const PosedCamera& camera,
                                                    const ObservedSilhouette& silhouette,
                                                    const std::vector<LyingCylinder>& starts,
                                                    const CylinderFitOptions& options);

}  // namespace camruler::solid
