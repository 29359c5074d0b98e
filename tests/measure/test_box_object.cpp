// Objects in a user's box (--box), on or beside the sheet: parsing, the plane's horizon, and a
// generated scene with an object on the table beside the sheet.
#include "camruler/measure/box_object.h"
#include "camruler/synth/scene.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace camruler::measure {
namespace {

TEST(ParsePixelBox, AcceptsFourNumbersWithPositiveSize) {
  const auto box = parse_pixel_box("10,20.5,300,40");
  ASSERT_TRUE(box);
  EXPECT_EQ(*box, cv::Rect2d(10, 20.5, 300, 40));
  for (const char* bad : {"", "1,2,3", "1,2,3,4,5", "1,2,0,4", "1,2,3,-4", "a,2,3,4", "1,2,3,4,",
                          "1e9,2,3,4", "nan,2,3,4"})
    EXPECT_FALSE(parse_pixel_box(bad)) << bad;
}

// A plane seen from a camera tilted 60 degrees: its horizon is an image row; a box across it is
// refused, and so is one whose corner lies over 5 times as deep as the reference point.
TEST(BoxOnPlane, TheHorizonAndFarAwayAreRefused) {
  // sheet_from_image with weight w(x, y) = 1 - y / 1000: the horizon is the row y = 1000, and a
  // point at row y lies 1 / w times as deep as row 0.
  const PlaneHomography sheet_from_image(cv::Matx33d(1, 0, 0, 0, 1, 0, 0, -0.001, 1));
  const cv::Point2d reference(500, 0);
  EXPECT_EQ(box_on_plane_problem({100, 100, 200, 200}, sheet_from_image, reference), "");
  EXPECT_NE(box_on_plane_problem({100, 900, 200, 200}, sheet_from_image, reference)
                .find("beyond the horizon"),
            std::string::npos);
  // Row 850: w = 0.15, more than 5 times as deep.
  EXPECT_NE(box_on_plane_problem({100, 700, 200, 150}, sheet_from_image, reference)
                .find("too far towards the horizon"),
            std::string::npos);
  EXPECT_EQ(box_on_plane_problem({100, 700, 200, 99}, sheet_from_image, reference), "");
}

// An A4 sheet and, beside it on the table, a 90 x 50 mm dark card: the model-free segmentation
// leaves it out (it is off the sheet); a box around it measures it on the sheet's plane.
TEST(BoxObject, AnObjectBesideTheSheetIsMeasuredOnItsPlane) {
  synth::SceneSpec spec;
  synth::SheetPlacement sheet;
  sheet.corner_in_world = {-105, -148.5};
  spec.sheets.push_back(sheet);
  spec.camera = synth::look_at({60, -60, 650}, {60, 0, 0}, 0.05, 1300, 1600, 1200);
  synth::FlatObject card;
  card.kind = "rectangle";
  card.outline_in_world = {{130, -25}, {220, -25}, {220, 25}, {130, 25}};
  card.bgr = {60, 40, 150};
  spec.flat_objects.push_back(card);
  const synth::RenderedScene scene = synth::render_scene(spec);

  cv::Rect2d box;
  {
    std::vector<cv::Point2f> corners;
    for (const auto& p : card.outline_in_world)
      corners.push_back(*spec.camera.project({p.x, p.y, 0}));
    const cv::Rect2f tight = cv::boundingRect(corners);
    box = cv::Rect2d(tight.x - 30, tight.y - 30, tight.width + 60, tight.height + 60);
  }
  MeasureOptions options;
  options.object_boxes_in_image = {box};
  const MeasureReport report = measure_image(scene.bgr, options);
  ASSERT_TRUE(report.ok()) << report.message;
  const auto boxed = std::find_if(report.objects.begin(), report.objects.end(),
                                  [](const auto& o) { return o.source == ObjectSource::kBox; });
  ASSERT_NE(boxed, report.objects.end());
  EXPECT_EQ(boxed->box_index, 1);
  EXPECT_TRUE(boxed->overhangs_sheet);
  // The mask is at most 400 px across the padded box: about a mask pixel of error per side.
  EXPECT_NEAR(boxed->metrics.length_mm, 90, 2.0);
  EXPECT_NEAR(boxed->metrics.width_mm, 50, 2.0);

  // A box outside the photo, and one with nothing in it, are clear errors.
  options.object_boxes_in_image = {cv::Rect2d(1500, 1100, 200, 200)};
  const MeasureReport outside = measure_image(scene.bgr, options);
  EXPECT_EQ(outside.failure, MeasureFailure::kInvalidBox);
  EXPECT_NE(outside.message.find("box 1 (1500,1100,200,200) lies outside the photo"),
            std::string::npos)
      << outside.message;
  options.object_boxes_in_image = {cv::Rect2d(10, 10, 4, 100)};
  EXPECT_NE(options.validate().find("box 1 is degenerate"), std::string::npos);
}

}  // namespace
}  // namespace camruler::measure
