#include "camruler/plane/board_calibration.h"
#include "camruler/plane/hough_board_finder.h"
#include "camruler/synth/workplane_scene.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace camruler::plane {
namespace {

synth::RandomWorkplaneOptions small_scene() {
  synth::RandomWorkplaneOptions o;
  o.width = 960, o.height = 720, o.f_px = 900;
  return o;
}

BoardSpec board_of(const synth::WorkplaneSceneSpec& spec) {
  return {spec.board_squares_x - 1, spec.board_squares_y - 1, spec.square_mm};
}

// Generated truth in the calibration's plane frame: the same frame rule on the true corners.
cv::Point2d truth_in_plane(const synth::WorkplaneScene& scene,
                           const synth::WorkplaneSceneSpec& spec, const PlaneCalibration& cal,
                           const cv::Point2d& world) {
  const BoardFrame frame = board_frame_from_grid(scene.grid_corners_in_image, board_of(spec),
                                                 cal.origin, cal.x_clockwise);
  const cv::Vec2d q = frame.plane_from_grid *
                      cv::Vec3d(world.x / spec.square_mm - 1, world.y / spec.square_mm - 1, 1);
  return {q[0], q[1]};
}

TEST(BoardFrame, TopLeftClockwiseOnAnUprightGrid) {
  // A 4x3 grid seen upright: (0,0) at top-left, i to the right, j down.
  const BoardSpec board{4, 3, 10};
  const std::array<cv::Point2d, 4> c = {cv::Point2d(100, 100), cv::Point2d(130, 100),
                                        cv::Point2d(130, 120), cv::Point2d(100, 120)};
  const BoardFrame f = board_frame_from_grid(c, board, OriginCorner::kTopLeft, true);
  EXPECT_EQ(f.origin_grid_corner, 0);
  EXPECT_EQ(f.corners_along_x, 4);
  EXPECT_EQ(f.corners_along_y, 3);
  const cv::Vec2d p = f.plane_from_grid * cv::Vec3d(2, 1, 1);
  EXPECT_DOUBLE_EQ(p[0], 30);  // (i + 1) * square
  EXPECT_DOUBLE_EQ(p[1], 20);
}

TEST(BoardFrame, BottomRightCounterClockwiseOnAFlippedGrid) {
  // The detector returned the grid rotated by 180 degrees: (0,0) at bottom-right.
  const BoardSpec board{4, 3, 10};
  const std::array<cv::Point2d, 4> c = {cv::Point2d(130, 120), cv::Point2d(100, 120),
                                        cv::Point2d(100, 100), cv::Point2d(130, 100)};
  const BoardFrame f = board_frame_from_grid(c, board, OriginCorner::kBottomRight, false);
  EXPECT_EQ(f.origin_grid_corner, 0);
  // Counter-clockwise on screen from bottom-right is up: along j here.
  EXPECT_EQ(f.corners_along_x, 3);
  const cv::Vec2d origin = f.plane_from_grid * cv::Vec3d(0, 0, 1);
  EXPECT_DOUBLE_EQ(origin[0], 10);
  EXPECT_DOUBLE_EQ(origin[1], 10);
  const cv::Vec2d p = f.plane_from_grid * cv::Vec3d(0, 2, 1);  // two steps up the screen
  EXPECT_DOUBLE_EQ(p[0], 30);
  EXPECT_DOUBLE_EQ(p[1], 10);
}

TEST(BoardCalibration, HomographyMapsGeneratedBoardPointsToTheirTruth) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const auto spec = synth::random_workplane_scene(small_scene(), seed);
    const auto scene = synth::render_workplane(spec, false);
    const auto report = calibrate_board(scene.bgr, board_of(spec), {});
    ASSERT_TRUE(report.calibration) << report.reason;
    const PlaneCalibration& cal = *report.calibration;
    EXPECT_LT(cal.rms_mm, 0.1);
    for (cv::Point2d world : {cv::Point2d(40, 60), cv::Point2d(150, 110), cv::Point2d(260, 190)}) {
      const cv::Point2d px = *spec.camera.project({world.x, world.y, 0});
      const cv::Point2d got = plane_from_pixel(cal, px);
      const cv::Point2d want = truth_in_plane(scene, spec, cal, world);
      EXPECT_NEAR(got.x, want.x, 0.15);
      EXPECT_NEAR(got.y, want.y, 0.15);
    }
  }
}

TEST(BoardCalibration, PoseFromGivenIntrinsicsMatchesTheCamera) {
  const auto spec = synth::random_workplane_scene(small_scene(), 4);
  const auto scene = synth::render_workplane(spec, false);
  BoardCalibrationOptions options;
  options.intrinsics = CameraIntrinsics{scene.intrinsics, {}, scene.bgr.size()};
  const auto report = calibrate_board(scene.bgr, board_of(spec), options);
  ASSERT_TRUE(report.calibration && report.calibration->pose);
  const CameraPose& pose = *report.calibration->pose;
  EXPECT_TRUE(pose.from_given_intrinsics);
  EXPECT_NEAR(pose.tilt_deg, scene.tilt_deg, 0.3);
  // The camera's height above the plane, seen through either frame.
  const cv::Vec3d c = -(pose.cam_from_plane.rotation.t() * pose.cam_from_plane.translation);
  EXPECT_NEAR(std::abs(c[2]), spec.camera.center_in_board().z, 2.0);
  EXPECT_EQ(c[2] > 0 ? 1 : -1, report.calibration->up_sign);
  // A point 30 mm above the plane projects where the camera puts it.
  const cv::Point2d world(150, 100);
  const cv::Point2d in_plane = truth_in_plane(scene, spec, *report.calibration, world);
  const auto px = pixel_from_plane(*report.calibration, {in_plane.x, in_plane.y, 30});
  ASSERT_TRUE(px);
  const cv::Point2d want = *spec.camera.project({world.x, world.y, 30});
  EXPECT_NEAR(px->x, want.x, 0.5);
  EXPECT_NEAR(px->y, want.y, 0.5);
}

TEST(BoardCalibration, EstimatedFocalIsCloseWithoutIntrinsics) {
  const auto spec = synth::random_workplane_scene(small_scene(), 5);
  const auto scene = synth::render_workplane(spec, false);
  const auto report = calibrate_board(scene.bgr, board_of(spec), {});
  ASSERT_TRUE(report.calibration && report.calibration->pose);
  EXPECT_FALSE(report.calibration->pose->from_given_intrinsics);
  EXPECT_NEAR(report.calibration->pose->intrinsics.camera_matrix(0, 0), spec.camera.f_px,
              0.03 * spec.camera.f_px);
}

TEST(BoardCalibration, NoBoardOrWrongSizeGivesAReason) {
  const cv::Mat blank(480, 640, CV_8UC3, cv::Scalar(120, 130, 140));
  const auto none = calibrate_board(blank, {8, 6, 25}, {});
  EXPECT_FALSE(none.calibration);
  EXPECT_FALSE(none.reason.empty());
  const auto spec = synth::random_workplane_scene(small_scene(), 6);
  const auto scene = synth::render_workplane(spec, false);
  const auto wrong = calibrate_board(scene.bgr, {9, 9, 25}, {});
  EXPECT_FALSE(wrong.calibration);
  BoardCalibrationOptions other;
  other.intrinsics = CameraIntrinsics{scene.intrinsics, {}, cv::Size(100, 100)};
  const auto mismatch = calibrate_board(scene.bgr, board_of(spec), other);
  EXPECT_FALSE(mismatch.calibration);
  EXPECT_NE(mismatch.reason.find("image size"), std::string::npos);
}

TEST(HoughBoardFinder, AgreesWithOpenCvOnGeneratedBoards) {
  for (uint64_t seed : {11u, 12u, 13u, 14u}) {
    SCOPED_TRACE(seed);
    const auto spec = synth::random_workplane_scene(small_scene(), seed);
    const auto scene = synth::render_workplane(spec, false);
    cv::Mat gray;
    cv::cvtColor(scene.bgr, gray, cv::COLOR_BGR2GRAY);
    const BoardSpec board = board_of(spec);
    const auto cv_corners = find_board_corners(gray, board, BoardFinder::kOpenCvSB, 1280);
    const auto hough = find_board_corners_hough(gray, board);
    ASSERT_TRUE(cv_corners);
    ASSERT_TRUE(hough);
    // Same physical corners, possibly in another of the grid's orders: compare the sets.
    double worst = 0;
    for (const cv::Point2f& p : *hough) {
      double nearest = 1e9;
      for (const cv::Point2f& q : *cv_corners) nearest = std::min(nearest, double(cv::norm(p - q)));
      worst = std::max(worst, nearest);
    }
    EXPECT_LT(worst, 0.3);
    // And the calibrations built from them agree on the plane.
    BoardCalibrationOptions hough_options;
    hough_options.finder = BoardFinder::kHough;
    const auto a = calibrate_board(scene.bgr, board, {});
    const auto b = calibrate_board(scene.bgr, board, hough_options);
    ASSERT_TRUE(a.calibration && b.calibration);
    const cv::Point2d px(scene.bgr.cols / 2.0, scene.bgr.rows / 2.0);
    EXPECT_LT(cv::norm(plane_from_pixel(*a.calibration, px) - plane_from_pixel(*b.calibration, px)),
              0.1);
  }
}

}  // namespace
}  // namespace camruler::plane
