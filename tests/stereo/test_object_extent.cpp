// The 3D extent from the disparity inside a box: the upright box fitted to points on a box's
// two visible faces (exact geometry), and the whole path from a generated stereo pair (a
// textured board in front of a textured wall) to its width, height and distance.
#include "camruler/stereo/object_extent.h"
#include "camruler/stereo/upright_box_fit.h"
#include "stereo_test_images.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camruler::stereo {
namespace {

// Points on the two faces a camera at the origin sees of an upright box (width 400 along yaw
// 30 degrees, depth 200, height 300) standing on the ground 500 mm below the camera, 3 m ahead.
std::vector<cv::Point3f> visible_faces_of_box() {
  const double yaw = 30 * CV_PI / 180, w = 400, d = 200, h = 300;
  const cv::Vec3d up(0, -1, 0), width_axis(std::cos(yaw), 0, std::sin(yaw));
  const cv::Vec3d depth_axis = up.cross(width_axis);
  const cv::Vec3d bottom_centre(0, 500, 3000);
  std::vector<cv::Point3f> pts;
  // One point per cell of a 40 x 30 grid on each face, at the cell's centre (as pixels sample it).
  for (int i = 0; i < 40; ++i)
    for (int k = 0; k < 30; ++k) {
      const double s = (i + 0.5) / 40 - 0.5, t = (k + 0.5) / 30;
      const cv::Vec3d front =
          bottom_centre - depth_axis * (d / 2) + width_axis * (s * w) + up * (t * h);
      const cv::Vec3d side =
          bottom_centre - width_axis * (w / 2) + depth_axis * (s * d) + up * (t * h);
      pts.emplace_back(float(front[0]), float(front[1]), float(front[2]));
      pts.emplace_back(float(side[0]), float(side[1]), float(side[2]));
    }
  return pts;
}

TEST(UprightBoxFit, TwoVisibleFacesGiveTheBoxsSidesYawAndCentre) {
  const auto box = fit_upright_box(visible_faces_of_box(), {0, -1, 0}, -500.0, 1.0);
  ASSERT_TRUE(box.has_value());
  EXPECT_NEAR(box->width_mm, 400, 8);
  EXPECT_NEAR(box->depth_mm, 200, 6);
  EXPECT_NEAR(box->height_mm, 300, 6);
  EXPECT_NEAR(box->yaw_deg, 30, 1);
  EXPECT_TRUE(box->depth_observed);
  EXPECT_TRUE(box->height_from_ground);
  EXPECT_NEAR(box->center_mm[0], 0, 8);
  EXPECT_NEAR(box->center_mm[1], 350, 6);
  EXPECT_NEAR(box->center_mm[2], 3000, 12);
}

TEST(UprightBoxFit, OneFaceSeenHasItsDepthUnobserved) {
  std::vector<cv::Point3f> front;
  for (int i = 0; i < 40; ++i)
    for (int k = 0; k < 100; ++k) front.emplace_back(-195.f + 10.f * i, 1.5f + 3.f * k, 3000.f);
  const auto box = fit_upright_box(front, {0, -1, 0}, std::nullopt, 1.0);
  ASSERT_TRUE(box.has_value());
  EXPECT_NEAR(box->width_mm, 400, 8);
  EXPECT_NEAR(box->height_mm, 300, 6);
  EXPECT_NEAR(box->yaw_deg, 0, 1);
  EXPECT_FALSE(box->depth_observed);
  EXPECT_FALSE(box->height_from_ground);
}

TEST(UprightBoxFit, TooFewPointsGiveNoBox) {
  EXPECT_FALSE(fit_upright_box({{0, 0, 1000}, {1, 1, 1000}}, {0, -1, 0}, std::nullopt, 1.0));
}

// A 400 x 300 mm textured board 2 m in front of a textured wall 6 m away, through a rectified
// rig with f = 600 px and a 100 mm baseline: the board shows 120 x 90 px at 30 px disparity.
TEST(ObjectExtent, ABoardInFrontOfAWallHasItsOwnSizeAndDistance) {
  const double f = 600, baseline = 100, z_board = 2000, z_wall = 6000;
  const cv::Size size(640, 480);
  const cv::Rect board(260, 200, 120, 90);
  cv::Mat left = test_images::texture(size, 3, 20, 235, 1.5);
  cv::Mat right = test_images::shifted(left, f * baseline / z_wall);
  const cv::Mat face = test_images::texture(board.size(), 4, 20, 235, 1.5);
  const int d_board = int(f * baseline / z_board);
  face.copyTo(left(board));
  face.copyTo(right(board - cv::Point(d_board, 0)));
  const DistanceModel model = DistanceModel::pinhole(f, baseline);
  const ObjectExtent e =
      measure_object_extent(left, right, cv::Rect2d(board), d_board, model, {319.5, 239.5}, {});
  ASSERT_TRUE(e.box.has_value()) << e.reason;
  ASSERT_TRUE(e.surface_distance_mm.has_value());
  EXPECT_NEAR(*e.surface_distance_mm, z_board, 0.01 * z_board);
  EXPECT_NEAR(e.box->width_mm, 400, 0.05 * 400);
  EXPECT_NEAR(e.box->height_mm, 300, 0.05 * 300);
  EXPECT_FALSE(e.box->depth_observed);
  EXPECT_FALSE(e.box->height_from_ground) << "the wall below is not a ground";
  EXPECT_NEAR(e.box->center_mm[2], z_board, 0.02 * z_board);
  EXPECT_EQ(e.corners_px.size(), 8u);
}

}  // namespace
}  // namespace camruler::stereo
