// The camera vocabulary: rigid transforms named by their frames, intrinsics with distortion, and
// the one look-at; laws (round trips, composition) and exact cases.
#include "camruler/core/camera_intrinsics.h"
#include "camruler/core/look_at.h"
#include "camruler/core/rigid3d.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <cmath>

namespace camruler {
namespace {

Rigid3d some_transform(double rx, double ry, double rz, cv::Vec3d t) {
  cv::Matx33d r;
  cv::Rodrigues(cv::Vec3d(rx, ry, rz), r);
  return {r, t};
}

void expect_near(const cv::Vec3d& a, const cv::Vec3d& b, double tol) {
  EXPECT_NEAR(cv::norm(a - b), 0.0, tol) << a << " vs " << b;
}

TEST(Rigid3d, InverseUndoesTheTransform) {
  const Rigid3d cam_from_world = some_transform(0.3, -0.7, 1.1, {10, -20, 500});
  const cv::Vec3d point_in_world(12, 34, -5);
  expect_near(cam_from_world.inverse() * (cam_from_world * point_in_world), point_in_world, 1e-9);
  expect_near((cam_from_world * cam_from_world.inverse()) * point_in_world, point_in_world, 1e-9);
}

TEST(Rigid3d, ComposesRightToLeft) {
  const Rigid3d b_from_a = some_transform(0.1, 0.2, 0.3, {1, 2, 3});
  const Rigid3d c_from_b = some_transform(-0.4, 0.5, 0.0, {-7, 0, 9});
  const cv::Vec3d x_in_a(3, -1, 4);
  expect_near((c_from_b * b_from_a) * x_in_a, c_from_b * (b_from_a * x_in_a), 1e-9);
}

TEST(Rigid3d, TargetOriginIsTheCameraCentre) {
  const Rigid3d cam_from_world = some_transform(0.2, 0.9, -0.3, {40, 5, 600});
  const cv::Vec3d centre = cam_from_world.target_origin_in_source();
  expect_near(cam_from_world * centre, {0, 0, 0}, 1e-9);
}

TEST(CameraIntrinsics, ProjectMatchesOpenCvWithDistortion) {
  CameraIntrinsics k = CameraIntrinsics::pinhole({1600, 1200}, 1450, {812.5, 590.25});
  k.camera_matrix(1, 1) = 1440;
  k.distortion = {-0.21, 0.06, 0.0012, -0.0008, -0.01};
  const std::vector<cv::Point3d> points{{0, 0, 500}, {120, -80, 450}, {-200, 150, 700}};
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(k.camera_matrix),
                    k.distortion, expected);
  for (size_t i = 0; i < points.size(); ++i) {
    const auto p = k.project({points[i].x, points[i].y, points[i].z});
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->x, expected[i].x, 1e-6);
    EXPECT_NEAR(p->y, expected[i].y, 1e-6);
  }
}

TEST(CameraIntrinsics, NothingBehindTheCamera) {
  const CameraIntrinsics k = CameraIntrinsics::pinhole({640, 480}, 500, {320, 240});
  EXPECT_FALSE(k.project({0, 0, -10}));
  EXPECT_FALSE(k.project({1, 1, 0}));
  EXPECT_FALSE(k.has_distortion());
}

TEST(LookAt, UpPointsUpInTheImage) {
  const CameraIntrinsics k = CameraIntrinsics::pinhole({1600, 1200}, 1000, {800, 600});
  const cv::Point3d eye(300, -400, 500), target(20, 30, 0);
  const Rigid3d cam_from_world = look_at(eye, target, {0, 0, 1}, {0, 1, 0}, 0);
  const auto at_target = k.project(cam_from_world * cv::Vec3d(20, 30, 0));
  ASSERT_TRUE(at_target);
  EXPECT_NEAR(at_target->x, 800, 1e-9);
  EXPECT_NEAR(at_target->y, 600, 1e-9);
  // A point above the target is straight above it in the image: image x level.
  const auto above = k.project(cam_from_world * cv::Vec3d(20, 30, 50));
  EXPECT_NEAR(above->x, 800, 1e-9);
  EXPECT_LT(above->y, 600);
  expect_near(cam_from_world.target_origin_in_source(), {300, -400, 500}, 1e-9);
  EXPECT_NEAR(cv::determinant(cam_from_world.rotation), 1.0, 1e-12);
}

TEST(LookAt, AlongUpUsesTheFallback) {
  // Straight down with "up" = world z: world y points up in the image instead.
  const Rigid3d cam_from_world = look_at({5, 5, 400}, {5, 5, 0}, {0, 0, 1}, {0, 1, 0}, 0);
  const cv::Vec3d y_axis_in_cam = cam_from_world.rotation * cv::Vec3d(0, 1, 0);
  expect_near(y_axis_in_cam, {0, -1, 0}, 1e-12);
  const cv::Vec3d x_axis_in_cam = cam_from_world.rotation * cv::Vec3d(1, 0, 0);
  expect_near(x_axis_in_cam, {1, 0, 0}, 1e-12);
}

TEST(LookAt, RollTurnsTheImageAboutTheAxis) {
  const cv::Point3d eye(0, -300, 400), target(0, 0, 0);
  const Rigid3d a = look_at(eye, target, {0, 0, 1}, {0, 1, 0}, 0);
  const Rigid3d b = look_at(eye, target, {0, 0, 1}, {0, 1, 0}, CV_PI / 2);
  // A quarter turn: the new image x is the old image y, the optical axis stays.
  auto row = [](const Rigid3d& t, int i) { return cv::Vec3d(t.rotation.row(i).val); };
  expect_near(row(b, 2), row(a, 2), 1e-12);
  expect_near(row(b, 0), row(a, 1), 1e-12);
  expect_near(row(b, 1), -row(a, 0), 1e-12);
}

}  // namespace
}  // namespace camruler
