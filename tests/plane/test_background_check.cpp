// A background photo against the calibration: the same camera passes (new noise, boxes on the
// board, other lighting), a moved camera is refused with a sentence, a board taken away cannot
// be checked and says so, another image size is refused.
#include "camruler/plane/background_check.h"
#include "camruler/synth/workplane_scene.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <filesystem>

namespace camruler::plane {
namespace {

struct Cell {
  synth::WorkplaneSceneSpec spec;
  PlaneCalibration calibration;
};

Cell calibrated_cell(uint64_t seed) {
  synth::RandomWorkplaneOptions o;
  o.width = 1280, o.height = 960, o.f_px = 1300;
  Cell cell;
  cell.spec = synth::random_workplane_scene(o, seed);
  const auto empty = synth::render_workplane(cell.spec, false);
  const BoardSpec board{cell.spec.board_squares_x - 1, cell.spec.board_squares_y - 1,
                        cell.spec.square_mm};
  const auto report = calibrate_board(empty.bgr, board, {});
  EXPECT_TRUE(report.calibration) << report.reason;
  if (report.calibration) cell.calibration = *report.calibration;
  return cell;
}

// The same cell photographed again: its own sensor noise.
cv::Mat photo_again(synth::WorkplaneSceneSpec spec, bool with_boxes) {
  spec.seed += 1000;
  return synth::render_workplane(spec, with_boxes).bgr;
}

TEST(BackgroundCheck, TheSameCameraPasses) {
  for (uint64_t seed : {41u, 42u}) {
    SCOPED_TRACE(seed);
    const Cell cell = calibrated_cell(seed);
    const auto again = check_background(photo_again(cell.spec, false), cell.calibration);
    EXPECT_TRUE(again.matches) << again.reason;
    EXPECT_TRUE(again.board_checked);
    EXPECT_EQ(again.corners_compared, int(cell.calibration.corners_in_image.size()));
    EXPECT_LT(again.max_shift_px, 0.3);
    // Boxes standing on the board hide some of its corners.
    const auto boxes = check_background(photo_again(cell.spec, true), cell.calibration);
    EXPECT_TRUE(boxes.matches) << boxes.reason;
    EXPECT_TRUE(boxes.board_checked);
    // Darker light.
    cv::Mat dim;
    photo_again(cell.spec, false).convertTo(dim, -1, 0.55, 5);
    const auto darker = check_background(dim, cell.calibration);
    EXPECT_TRUE(darker.matches) << darker.reason;
    EXPECT_TRUE(darker.board_checked);
    // The corner test alone, where the whole board is not searched for.
    BackgroundCheckOptions local_only;
    local_only.search_whole_photo = false;
    const auto local = check_background(photo_again(cell.spec, true), cell.calibration, local_only);
    EXPECT_TRUE(local.matches) << local.reason;
    EXPECT_TRUE(local.board_checked);
    EXPECT_LT(local.median_shift_px, 0.3);
  }
}

TEST(BackgroundCheck, TheCornerTestAloneSeesANudgedCamera) {
  const Cell cell = calibrated_cell(46);
  synth::WorkplaneSceneSpec moved = cell.spec;
  moved.camera.cam_from_board.translation += cv::Vec3d(2.0, 1.0, 0);
  BackgroundCheckOptions local_only;
  local_only.search_whole_photo = false;
  const auto check = check_background(photo_again(moved, true), cell.calibration, local_only);
  EXPECT_FALSE(check.matches) << check.median_shift_px;
  EXPECT_TRUE(check.board_checked);
  EXPECT_GT(check.median_shift_px, 2.0);
}

TEST(BackgroundCheck, AMovedCameraIsRefused) {
  const Cell cell = calibrated_cell(43);
  for (double shift_mm : {3.0, 40.0}) {  // a nudge of a few pixels, and a different view
    SCOPED_TRACE(shift_mm);
    synth::WorkplaneSceneSpec moved = cell.spec;
    moved.camera.cam_from_board.translation += cv::Vec3d(shift_mm, 0, 0);
    const cv::Point3d centre(110, 80, 0);
    const double image_shift =
        cv::norm(*moved.camera.project(centre) - *cell.spec.camera.project(centre));
    ASSERT_GT(image_shift, 3.0);
    const auto check = check_background(photo_again(moved, false), cell.calibration);
    EXPECT_FALSE(check.matches) << image_shift << " px: " << check.corners_compared
                                << " corners, median shift " << check.median_shift_px;
    EXPECT_TRUE(check.board_checked);
    EXPECT_NE(check.reason.find("the camera or the board moved since calibration"),
              std::string::npos)
        << check.reason;
  }
}

// The camera moved by exactly one square along the board: every inner corner of the photo lies
// where a calibrated one was, with the pattern's polarity flipped, and two squares further on
// the polarity is back; the squares' outer edge lines then alternate.
TEST(BackgroundCheck, AShiftByWholeSquaresIsRefusedWithoutTheSearch) {
  const Cell cell = calibrated_cell(47);
  BackgroundCheckOptions local_only;
  local_only.search_whole_photo = false;
  for (int squares : {1, 2}) {
    SCOPED_TRACE(squares);
    synth::WorkplaneSceneSpec moved = cell.spec;
    moved.camera.cam_from_board.translation -=
        moved.camera.cam_from_board.rotation * cv::Vec3d(squares * cell.spec.square_mm, 0, 0);
    const auto check = check_background(photo_again(moved, false), cell.calibration, local_only);
    EXPECT_FALSE(check.matches) << check.corners_compared << " corners, median "
                                << check.median_shift_px << " px";
    EXPECT_NE(check.reason.find("moved since calibration"), std::string::npos) << check.reason;
  }
}

TEST(BackgroundCheck, ABoardTakenAwayCannotBeCheckedAndSaysSo) {
  const Cell cell = calibrated_cell(44);
  cv::Mat photo = photo_again(cell.spec, false);
  const double m = cell.spec.margin_mm + 2;
  const double sx = cell.spec.board_squares_x * cell.spec.square_mm,
               sy = cell.spec.board_squares_y * cell.spec.square_mm;
  std::vector<cv::Point> paper;
  for (const cv::Point2d& p : {cv::Point2d(-m, -m), cv::Point2d(sx + m, -m),
                               cv::Point2d(sx + m, sy + m), cv::Point2d(-m, sy + m)}) {
    const cv::Point2d px = *cell.spec.camera.project({p.x, p.y, 0});
    paper.emplace_back(int(px.x), int(px.y));
  }
  cv::fillConvexPoly(photo, paper, cv::Scalar(110, 120, 130));
  const auto check = check_background(photo, cell.calibration);
  EXPECT_TRUE(check.matches);
  EXPECT_FALSE(check.board_checked);
  EXPECT_NE(check.reason.find("not in view"), std::string::npos) << check.reason;
}

TEST(BackgroundCheck, AnotherImageSizeIsRefused) {
  const Cell cell = calibrated_cell(45);
  cv::Mat small;
  cv::resize(photo_again(cell.spec, false), small, cv::Size(640, 480));
  const auto check = check_background(small, cell.calibration);
  EXPECT_FALSE(check.matches);
  EXPECT_NE(check.reason.find("640x480"), std::string::npos) << check.reason;
  EXPECT_NE(check.reason.find("1280x960"), std::string::npos) << check.reason;
  EXPECT_FALSE(check_background(cv::Mat(), cell.calibration).matches);
}

// The independent renderer's cells: each cell's photo with boxes matches the calibration made on
// its empty photo; another cell's empty photo (another camera position) does not.
TEST(BackgroundCheckPlaneDev, EachCellMatchesItselfAndNotTheNext) {
  const std::filesystem::path dir = std::filesystem::path(CAMRULER_SHARED_DIR) / "data/plane_dev";
  if (!std::filesystem::exists(dir / "0000_empty.jpg") ||
      !std::filesystem::exists(dir / "0001_empty.jpg"))
    GTEST_SKIP() << "../shared/data/plane_dev is absent: the independent renders are not here";
  auto path = [&](int index, const char* suffix) {
    char name[32];
    std::snprintf(name, sizeof name, "%04d%s.jpg", index, suffix);
    return (dir / name).string();
  };
  for (int index = 0; index < 2; ++index) {
    SCOPED_TRACE(index);
    const auto report = calibrate_board(cv::imread(path(index, "_empty")), {10, 7, 20}, {});
    ASSERT_TRUE(report.calibration) << report.reason;
    const auto same = check_background(cv::imread(path(index, "")), *report.calibration);
    EXPECT_TRUE(same.matches) << same.reason;
    EXPECT_TRUE(same.board_checked);
    const auto other = check_background(cv::imread(path(1 - index, "_empty")), *report.calibration);
    EXPECT_FALSE(other.matches);
    EXPECT_NE(other.reason.find("moved since calibration"), std::string::npos) << other.reason;
  }
}

}  // namespace
}  // namespace camruler::plane
