// The solid fits recover a cuboid and cylinders from the exact image of their own model, seen by
// an oblique camera, from starts that are off in every parameter.
#include "camruler/solid/convex_silhouette.h"
#include "camruler/solid/cuboid_fit.h"
#include "camruler/solid/cylinder_fit.h"
#include "camruler/solid/metric_plane_camera.h"
#include "camruler/solid/posed_camera.h"
#include "oblique_camera.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace camruler::solid {
namespace {

using testing_support::oblique_camera;
using testing_support::silhouette_of;

TEST(PosedCamera, CameraSideIsUp) {
  const PosedCamera camera = oblique_camera(30, 400, {100, 150});
  EXPECT_NEAR(camera.centre_up().z, 400 * std::cos(CV_PI / 6), 1e-9);
  const auto on_plane = camera.project({100, 150, 0});
  ASSERT_TRUE(on_plane);
  EXPECT_NEAR(on_plane->x, 800, 1e-6);
  EXPECT_NEAR(on_plane->y, 600, 1e-6);
  // A point above the target appears higher in the image (smaller y) for this camera.
  EXPECT_LT(camera.project({100, 150, 50})->y, 600);
}

TEST(CuboidFit, RecoversABoxFromItsSilhouetteAndTopEdge) {
  const PosedCamera camera = oblique_camera(35, 450, {100, 150});
  const Cuboid truth{{110, 140}, 0.4, 90, 50, 60};
  const auto corners = cuboid_corners(truth);
  const std::vector<cv::Point2f> silhouette =
      silhouette_of(camera, {corners.begin(), corners.end()});
  const Cuboid start{{104, 146}, 0.3, 100, 58, 30};
  const CuboidFitReport fit = fit_cuboid(camera, silhouette, {}, {start}, {});
  ASSERT_TRUE(fit.cuboid) << fit.reason;
  EXPECT_NEAR(fit.cuboid->length_mm, 90, 0.3);
  EXPECT_NEAR(fit.cuboid->width_mm, 50, 0.3);
  EXPECT_NEAR(fit.cuboid->height_mm, 60, 0.3);
  EXPECT_NEAR(fit.cuboid->center_in_plane.x, 110, 0.3);
  EXPECT_NEAR(fit.cuboid->center_in_plane.y, 140, 0.3);
  EXPECT_LT(fit.rms_px, 0.5);
}

TEST(CylinderFit, RecoversAStandingCan) {
  const PosedCamera camera = oblique_camera(30, 450, {100, 150});
  const StandingCylinder truth{{90, 160}, 33, 110};
  const auto silhouette = silhouette_of(camera, rim_points(truth, 180));
  const auto fit = fit_standing_cylinder(camera, silhouette, {{{95, 150}, 40, 60}}, {});
  ASSERT_TRUE(fit.cylinder);
  EXPECT_NEAR(fit.cylinder->radius_mm, 33, 0.3);
  EXPECT_NEAR(fit.cylinder->height_mm, 110, 0.5);
  EXPECT_NEAR(fit.cylinder->center_in_plane.x, 90, 0.3);
  EXPECT_NEAR(fit.cylinder->center_in_plane.y, 160, 0.3);
}

TEST(CylinderFit, RecoversALyingRoll) {
  const PosedCamera camera = oblique_camera(40, 450, {100, 150});
  const LyingCylinder truth{{100, 150}, 0.7, 12, 140};
  const auto silhouette = silhouette_of(camera, rim_points(truth, 180));
  const auto fit = fit_lying_cylinder(camera, silhouette, {{{104, 147}, 0.6, 16, 125}}, {});
  ASSERT_TRUE(fit.cylinder);
  EXPECT_NEAR(fit.cylinder->radius_mm, 12, 0.2);
  EXPECT_NEAR(fit.cylinder->length_mm, 140, 0.5);
  EXPECT_NEAR(fit.cylinder->yaw_rad, 0.7, 0.01);
}

TEST(CylinderFit, NoStartNoFit) {
  const PosedCamera camera = oblique_camera(30, 450, {100, 150});
  const auto silhouette =
      silhouette_of(camera, rim_points(StandingCylinder{{90, 160}, 33, 110}, 90));
  EXPECT_FALSE(fit_standing_cylinder(camera, silhouette, {}, {}).cylinder);
  EXPECT_FALSE(fit_standing_cylinder(camera, std::vector<cv::Point2f>{}, {{{90, 160}, 30, 100}}, {})
                   .cylinder);
}

}  // namespace
}  // namespace camruler::solid

namespace camruler::solid {
namespace {

// image_from_plane = K [r1 r2 t] of a posed camera.
cv::Matx33d image_from_plane_of(const PosedCamera& c) {
  const cv::Matx33d& r = c.rotation_cam_from_plane;
  const cv::Vec3d& t = c.translation_cam_from_plane;
  return c.camera_matrix *
         cv::Matx33d(r(0, 0), r(0, 1), t[0], r(1, 0), r(1, 1), t[1], r(2, 0), r(2, 1), t[2]);
}

TEST(MetricFocal, RecoveredWhereOrthogonalityAloneIsUndefined) {
  // Tilted about the plane's x axis: one vanishing point at infinity, yet the focal is defined.
  const PosedCamera camera = testing_support::oblique_camera(30, 450, {100, 150});
  const auto f = focal_from_metric_homography(image_from_plane_of(camera), {800, 600});
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->focal_px, 1500, 1e-6 * 1500);
  EXPECT_NEAR(f->tilt_deg, 30, 1e-6);
}

TEST(MetricFocal, UndefinedStraightDown) {
  const PosedCamera camera = testing_support::oblique_camera(2, 450, {100, 150});
  EXPECT_FALSE(focal_from_metric_homography(image_from_plane_of(camera), {800, 600}));
}

}  // namespace
}  // namespace camruler::solid
