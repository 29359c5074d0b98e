#include "camruler/eval/measure_score.h"
#include "camruler/eval/measure_tally.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camruler::eval {
namespace {

using Corners = std::array<cv::Point2d, 4>;

// A 30 x 40 px sheet: diagonal 50 px.
const Corners kSheet = {cv::Point2d(0, 0), cv::Point2d(30, 0), cv::Point2d(30, 40),
                        cv::Point2d(0, 40)};

TrueObject square_object(double x0, double y0, double size_px, double length, double width,
                         double height) {
  TrueObject t;
  t.shape = "box";
  t.silhouette_px = {
      {x0, y0}, {x0 + size_px, y0}, {x0 + size_px, y0 + size_px}, {x0, y0 + size_px}};
  t.length_mm = length;
  t.width_mm = width;
  t.height_mm = height;
  return t;
}

TEST(SheetCornerError, AnyStartingCornerAndEitherDirectionMatch) {
  const Corners shifted = {kSheet[2], kSheet[3], kSheet[0], kSheet[1]};
  const Corners reversed = {kSheet[1], kSheet[0], kSheet[3], kSheet[2]};
  EXPECT_DOUBLE_EQ(sheet_corner_error(shifted, kSheet), 0.0);
  EXPECT_DOUBLE_EQ(sheet_corner_error(reversed, kSheet), 0.0);
}

TEST(SheetCornerError, IsTheWorstCornerOverTheDiagonal) {
  Corners off = kSheet;
  off[1] += cv::Point2d(3, 4);  // 5 px of a 50 px diagonal
  off[2] += cv::Point2d(0, 1);
  EXPECT_DOUBLE_EQ(sheet_corner_error(off, kSheet), 0.1);
}

TEST(FootprintError, SortsBothSidesLongFirst) {
  EXPECT_DOUBLE_EQ(footprint_error_mm(50, 80, 85.6, 54), (5.6 + 4) / 2);
  EXPECT_DOUBLE_EQ(footprint_error_mm(80, 50, 54, 85.6), (5.6 + 4) / 2);
}

TEST(ScoreScene, AMadeUpReport) {
  TrueScene truth;
  truth.sheet_corners_px = kSheet;
  truth.objects.push_back(square_object(0, 0, 10, 85.6, 54, 0.8));  // flat card
  truth.objects.push_back(square_object(20, 0, 10, 60, 40, 30));    // box
  truth.objects.push_back(square_object(0, 20, 10, 20, 20, 1));     // truncated
  truth.objects.back().truncated = true;
  truth.objects.push_back(square_object(20, 20, 10, 30, 10, 1));  // mostly hidden
  truth.objects.back().visible_fraction = 0.9;
  ReportedScene reported;
  reported.sheet_found = true;
  reported.sheet_corners_px = Corners{kSheet[1], kSheet[2], kSheet[3], kSheet[0]};
  reported.objects = {{{5, 5}, 54.5, 86.6, {}, ""},  // the card, sides swapped: error (1 + 0.5) / 2
                      {{2, 2}, 10, 10, {}, ""},      // the card again: split
                      {{25, 5}, 62, 41, 33.5, "box"},  // the box: (2 + 1) / 2, height 3.5 off
                      {{15, 15}, 5, 5, {}, ""},        // between the objects: spurious
                      {{5, 25}, 20, 20, {}, ""}};      // the truncated one: matched but not scored
  const SceneScore s = score_scene(truth, reported);
  EXPECT_TRUE(s.sheet_found);
  ASSERT_TRUE(s.corner_error);
  EXPECT_DOUBLE_EQ(*s.corner_error, 0.0);
  EXPECT_FALSE(s.wrong_sheet);
  EXPECT_EQ(s.spurious, 1);
  ASSERT_EQ(s.objects.size(), 4u);
  EXPECT_TRUE(s.objects[0].scored && s.objects[0].flat);
  EXPECT_EQ(s.objects[0].reports, 2);
  EXPECT_DOUBLE_EQ(s.objects[0].error_mm, 0.75);  // the first report counts
  EXPECT_DOUBLE_EQ(s.objects[0].length_mm, 86.6);
  EXPECT_TRUE(s.objects[1].scored && !s.objects[1].flat);
  EXPECT_DOUBLE_EQ(s.objects[1].error_mm, 1.5);
  EXPECT_DOUBLE_EQ(s.objects[1].length_error_mm, 2);
  EXPECT_DOUBLE_EQ(s.objects[1].width_error_mm, 1);
  ASSERT_TRUE(s.objects[1].height_error_mm);
  EXPECT_DOUBLE_EQ(*s.objects[1].height_error_mm, 3.5);
  EXPECT_EQ(s.objects[1].reported_shape, "box");
  EXPECT_FALSE(s.objects[0].height_error_mm);  // no height reported for the card
  EXPECT_FALSE(s.objects[2].scored);
  EXPECT_EQ(s.objects[2].reports, 1);
  EXPECT_FALSE(s.objects[3].scored);

  MeasureTally tally;
  tally.add(s);
  EXPECT_EQ(tally.scenes, 1);
  EXPECT_EQ(tally.sheets_found, 1);
  EXPECT_EQ(tally.flat_objects, 1);
  EXPECT_EQ(tally.flat_matched, 1);
  EXPECT_EQ(tally.solid_objects, 1);
  EXPECT_EQ(tally.solid_matched, 1);
  EXPECT_DOUBLE_EQ(tally.flat_mae_mm(), 0.75);
  EXPECT_DOUBLE_EQ(tally.solid_mae_mm(), 1.5);
  EXPECT_EQ(tally.split, 1);
  EXPECT_EQ(tally.spurious, 1);
}

TEST(ScoreScene, AWrongSheetIsFoundButCounted) {
  TrueScene truth;
  truth.sheet_corners_px = kSheet;
  ReportedScene reported;
  reported.sheet_found = true;
  Corners off = kSheet;
  off[3].x += 0.6;  // 1.2% of the diagonal
  reported.sheet_corners_px = off;
  const SceneScore s = score_scene(truth, reported);
  EXPECT_TRUE(s.sheet_found);
  EXPECT_TRUE(s.wrong_sheet);
  off[3].x = 0.4;  // 0.8%
  reported.sheet_corners_px = off;
  EXPECT_FALSE(score_scene(truth, reported).wrong_sheet);
}

TEST(ScoreScene, NoSheetLeavesEveryObjectUnmatched) {
  TrueScene truth;
  truth.sheet_corners_px = kSheet;
  truth.objects.push_back(square_object(0, 0, 10, 85.6, 54, 0.8));
  ReportedScene reported;  // not found, yet with a stray report
  reported.objects = {{{5, 5}, 85.6, 54, {}, ""}, {{50, 50}, 1, 1, {}, ""}};
  const SceneScore s = score_scene(truth, reported);
  EXPECT_FALSE(s.sheet_found);
  EXPECT_FALSE(s.corner_error);
  EXPECT_EQ(s.objects[0].reports, 0);
  EXPECT_TRUE(std::isnan(s.objects[0].error_mm));
  EXPECT_EQ(s.spurious, 0);
  MeasureTally tally;
  tally.add(s);
  EXPECT_EQ(tally.flat_objects, 1);
  EXPECT_EQ(tally.flat_matched, 0);
  EXPECT_TRUE(std::isnan(tally.flat_mae_mm()));
}

TEST(TiltBand, EachBandHoldsItsUpperBound) {
  EXPECT_EQ(tilt_band(0), "0-10");
  EXPECT_EQ(tilt_band(10), "0-10");
  EXPECT_EQ(tilt_band(10.01), "10-30");
  EXPECT_EQ(tilt_band(30), "10-30");
  EXPECT_EQ(tilt_band(50), "30-50");
  EXPECT_EQ(tilt_band(51), "50+");
}

TEST(GroupedTally, GroupsByTextureLightingItsExtrasAndTilt) {
  GroupedTally tally;
  TrueScene a, b;
  a.texture = "wood", a.lighting = "dim", a.tilt_deg = 5;
  b.texture = "stone", b.lighting = "dim+coloured+glare", b.tilt_deg = 40;
  SceneScore found;
  found.sheet_found = true;
  tally.add(a, found);
  tally.add(b, SceneScore{});
  EXPECT_EQ(tally.all.scenes, 2);
  EXPECT_EQ(tally.all.sheets_found, 1);
  EXPECT_EQ(tally.by_texture.at("wood").sheets_found, 1);
  EXPECT_EQ(tally.by_texture.at("stone").sheets_found, 0);
  EXPECT_EQ(tally.by_lighting.at("dim").scenes, 2);
  EXPECT_EQ(tally.by_tilt.at("30-50").scenes, 1);
  EXPECT_EQ(tally.by_light_extra.size(), 2u);
  EXPECT_EQ(tally.by_light_extra.at("coloured").scenes, 1);
  EXPECT_EQ(tally.by_light_extra.at("glare").scenes, 1);
}

}  // namespace
}  // namespace camruler::eval

namespace camruler::eval {
namespace {

TEST(SolidShapeTally, LengthWidthAndHeightErrorsPerShape) {
  SolidShapeTally t;
  ObjectScore right;
  right.scored = true, right.reports = 1, right.reported_shape = "box";
  right.length_error_mm = 1, right.width_error_mm = 0.5, right.height_error_mm = 2;
  ObjectScore no_height = right;
  no_height.reported_shape = "other", no_height.height_error_mm.reset();
  no_height.length_error_mm = 3;
  ObjectScore missing;
  missing.scored = true;
  t.add("box", right);
  t.add("box", no_height);
  t.add("box", missing);
  EXPECT_EQ(t.objects, 3);
  EXPECT_EQ(t.matched, 2);
  EXPECT_EQ(t.shape_right, 1);
  EXPECT_EQ(t.heights, 1);
  EXPECT_DOUBLE_EQ(t.length_mae_mm(), 2);
  EXPECT_DOUBLE_EQ(t.width_mae_mm(), 0.5);
  EXPECT_DOUBLE_EQ(t.height_mae_mm(), 2);
  EXPECT_TRUE(std::isnan(SolidShapeTally{}.height_mae_mm()));
}

}  // namespace
}  // namespace camruler::eval
