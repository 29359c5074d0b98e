#include "camruler/eval/locate_score.h"
#include "camruler/eval/locate_tally_text.h"
#include "camruler/eval/locate_truth.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camruler::eval {
namespace {

plane::LocatedObject object_at(cv::Point2d naive, std::optional<cv::Point2d> cuboid = {}) {
  plane::LocatedObject o;
  o.naive_center_mm = naive;
  o.ratio_center_mm = naive;
  if (cuboid) {
    o.cuboid = plane::Cuboid{};
    o.cuboid->center_in_plane = *cuboid;
    o.cuboid->length_mm = 50, o.cuboid->width_mm = 30, o.cuboid->height_mm = 20;
  }
  return o;
}

TEST(ScoreLocateScene, NearestUnusedObjectWithinTheRadiusMatches) {
  plane::LocateReport report;
  report.objects = {object_at({100, 0}), object_at({3, 4}), object_at({500, 500})};
  const std::vector<TrueBox> truths = {
      {{0, 0}, 30, 50, 20, true}, {{100, 30}, 1, 1, 1, false}, {{1000, 0}, 1, 1, 1, true}};
  const LocateSceneScore s = score_locate_scene(report, truths);
  ASSERT_EQ(s.boxes.size(), 3u);
  EXPECT_EQ(s.boxes[0].object, 1);
  EXPECT_DOUBLE_EQ(s.boxes[0].naive.err, 5.0);
  EXPECT_DOUBLE_EQ(s.boxes[0].naive.dx, 3.0);
  EXPECT_EQ(s.boxes[1].object, 0);  // 30 mm away: inside the 40 mm radius
  EXPECT_EQ(s.boxes[2].object, -1);
  ASSERT_EQ(s.spurious.size(), 1u);
  EXPECT_EQ(s.spurious[0], 2);
}

TEST(ScoreLocateScene, CuboidCentreDecidesTheMatchAndSizesCompareLongWithLong) {
  plane::LocateReport report;
  // Naive centre far off, cuboid centre right: matched by the cuboid.
  report.objects = {object_at({60, 0}, cv::Point2d(1, 0))};
  const std::vector<TrueBox> truths = {{{0, 0}, 30, 52, 23, true}};
  const LocateSceneScore s = score_locate_scene(report, truths);
  ASSERT_EQ(s.boxes[0].object, 0);
  ASSERT_TRUE(s.boxes[0].cuboid && s.boxes[0].size && s.boxes[0].height_error_mm);
  EXPECT_DOUBLE_EQ(s.boxes[0].cuboid->err, 1.0);
  EXPECT_DOUBLE_EQ(s.boxes[0].size->dx, 2.0);  // 50 against the longer 52
  EXPECT_DOUBLE_EQ(s.boxes[0].size->dy, 0.0);  // 30 against the shorter 30
  EXPECT_DOUBLE_EQ(*s.boxes[0].height_error_mm, 3.0);
}

TEST(LocateTally, SumsOnAndOffTheBoardApart) {
  plane::LocateReport report;
  report.objects = {object_at({0, 0}, cv::Point2d(1, 0)), object_at({200, 0}, cv::Point2d(203, 0)),
                    object_at({900, 900})};
  report.objects[1].reliable = false;
  const std::vector<TrueBox> truths = {
      {{0, 0}, 30, 50, 20, true}, {{200, 0}, 30, 50, 20, false}, {{-500, 0}, 1, 1, 1, true}};
  LocateTally tally;
  tally.add(score_locate_scene(report, truths), truths, report);
  EXPECT_EQ(tally.truths, 3);
  EXPECT_EQ(tally.truths_off, 1);
  EXPECT_EQ(tally.missed, 1);
  EXPECT_EQ(tally.spurious, 1);
  EXPECT_EQ(tally.unreliable, 1);
  EXPECT_DOUBLE_EQ(tally.cuboid.mean_error(), 2.0);
  EXPECT_DOUBLE_EQ(tally.cuboid_on.mean_error(), 1.0);
  EXPECT_DOUBLE_EQ(tally.cuboid_off.mean_error(), 3.0);
  EXPECT_DOUBLE_EQ(tally.cuboid_reliable.mean_error(), 1.0);
  EXPECT_TRUE(std::isnan(tally.corrected_pose.mean_error()));
  const std::string table = locate_table_text(tally, true, "half");
  EXPECT_NE(table.find("boxes 3 (1 off the board), missed 1, spurious 1"), std::string::npos);
  EXPECT_NE(table.find("cuboid, off board"), std::string::npos);
}

TEST(LocateSceneRows, MissedBoxesAreSaidEvenWhenQuiet) {
  plane::LocateReport report;
  report.objects = {object_at({0, 0})};
  const std::vector<TrueBox> truths = {{{0, 0}, 1, 1, 10, true}, {{300, 0}, 1, 1, 20, false}};
  const LocateSceneScore s = score_locate_scene(report, truths);
  const std::string quiet = locate_scene_rows("0007", 25, truths, s, report, true);
  EXPECT_EQ(quiet, "0007  2     25.0   20.0 | missed (off the board)\n");
  EXPECT_NE(locate_scene_rows("0007", 25, truths, s, report, false).find("0007  1 "),
            std::string::npos);
}

TEST(TrueBoxesInPlane, CellCentresGoThroughTheImageOntoThePlane) {
  LocateCellTruth cell;
  cell.board = {10, 7, 20};
  cell.image_from_board_mm = cv::Matx33d(2, 0, 100, 0, 2, 50, 0, 0, 1);  // board mm -> px
  cell.boxes = {{{10, 10}, 30, 20, 15}, {{-30, 10}, 30, 20, 15}};
  plane::PlaneCalibration cal;
  cal.plane_from_image = cv::Matx33d(0.5, 0, -50, 0, 0.5, -25, 0, 0, 1);  // its inverse
  const std::vector<TrueBox> boxes = true_boxes_in_plane(cell, cal);
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_NEAR(boxes[0].center_mm.x, 10, 1e-12);
  EXPECT_NEAR(boxes[0].center_mm.y, 10, 1e-12);
  EXPECT_TRUE(boxes[0].on_board);
  EXPECT_FALSE(boxes[1].on_board);  // beyond the square outside the inner corners
  EXPECT_DOUBLE_EQ(boxes[1].height_mm, 15);
}

}  // namespace
}  // namespace camruler::eval
