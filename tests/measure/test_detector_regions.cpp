// Detector boxes in a measurement: a box on the sheet labels the model-free outline it holds; a
// box beside the sheet is segmented inside the box and measured on the sheet's plane.
#include "camruler/measure/detector_regions.h"
#include "camruler/synth/scene.h"

#include <gtest/gtest.h>

namespace camruler::measure {
namespace {

TEST(DetectorRegions, LabelsOnTheSheetAndMeasuresBesideIt) {
  synth::SceneSpec spec;
  spec.camera = synth::look_at({170, 148.5, 560}, {170, 148.5, 0}, 0, 1300, 1600, 1200);
  spec.sheets.push_back(synth::SheetPlacement{});
  synth::FlatObject on_sheet;
  on_sheet.kind = "rectangle";
  on_sheet.outline_in_world = {{40, 60}, {125.6, 60}, {125.6, 113.98}, {40, 113.98}};
  spec.flat_objects.push_back(on_sheet);
  synth::FlatObject beside;  // a light card on the dark table, 30 mm right of the sheet
  beside.kind = "rectangle";
  beside.outline_in_world = {{240, 120}, {300, 120}, {300, 160}, {240, 160}};
  beside.bgr = {200, 230, 240};
  spec.flat_objects.push_back(beside);
  const auto scene = synth::render_scene(spec);

  const MeasureOptions defaults;
  MeasureReport report = measure_image(scene.bgr, defaults);
  ASSERT_TRUE(report.ok()) << report.message;
  ASSERT_EQ(report.objects.size(), 1u);

  std::vector<detect::Detection> detections;
  for (const auto& t : scene.truth.objects) {
    detect::Detection d;
    d.box_in_image = cv::Rect2d(t.bbox_in_image.x - 6, t.bbox_in_image.y - 6,
                                t.bbox_in_image.width + 12, t.bbox_in_image.height + 12);
    d.class_name = t.overhangs_sheet || t.center_in_sheet.x > 210 ? "card_beside" : "card";
    d.score = 0.9f;
    detections.push_back(d);
  }
  detect::Detection sheet_box;
  sheet_box.class_name = "A4_Sheet";
  sheet_box.box_in_image = cv::Rect2d(0, 0, 1600, 1200);
  detections.push_back(sheet_box);

  apply_detections(scene.bgr, detections, defaults.reference_class_names, report);
  ASSERT_EQ(report.objects.size(), 2u);
  int labelled = 0;
  for (const auto& o : report.objects) {
    if (o.label == "card") {
      ++labelled;
      EXPECT_NEAR(o.metrics.length_mm, 85.6, 0.5);
    } else {
      EXPECT_EQ(o.label, "card_beside");
      EXPECT_NEAR(o.metrics.length_mm, 60.0, 3.0);
      EXPECT_NEAR(o.metrics.width_mm, 40.0, 3.0);
    }
  }
  EXPECT_EQ(labelled, 1);
}

}  // namespace
}  // namespace camruler::measure
