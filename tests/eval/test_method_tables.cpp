#include "camruler/eval/method_tables.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camruler::eval {
namespace {

synth::SceneTruth one_card_scene() {
  synth::SceneTruth truth;
  truth.lighting = "dim";
  truth.tilt_deg = 5;
  synth::ObjectTruth card;
  card.kind = "rectangle";
  card.metrics.length_mm = 85.6;
  card.metrics.width_mm = 54;
  card.center_in_image = {100, 100};
  truth.objects.push_back(card);
  synth::ObjectTruth box = card;  // 3D: left out of these tables
  box.kind = "box";
  box.height_mm = 20;
  truth.objects.push_back(box);
  return truth;
}

measure::MeasureReport report_with(double length, double width, cv::Point2d center) {
  measure::MeasureReport r;
  r.mm_per_px_at_center = 0.5;
  measure::ObjectMeasurement o;
  o.metrics.length_mm = length;
  o.metrics.width_mm = width;
  o.center_in_image = center;
  r.objects.push_back(o);
  return r;
}

TEST(ErrorStat, MeanAbsoluteAndPercent) {
  ErrorStat s;
  EXPECT_TRUE(std::isnan(s.mae()));
  s.add(101, 100);
  s.add(48, 50);
  EXPECT_DOUBLE_EQ(s.mae(), 1.5);
  EXPECT_DOUBLE_EQ(s.mape(), 2.5);
}

TEST(MethodTables, MatchesTheNearestCentreWithinAThirdOfTheWidth) {
  MethodTables tables;
  // Plane: 1 px off, matched (errors 0.4 and 1.0). Bbox: 60 px off, beyond 54 / 3 / 0.5 + 3 px.
  const std::string lines = tables.add(report_with(86.0, 55.0, {101, 100}),
                                       report_with(80, 50, {160, 100}), one_card_scene());
  EXPECT_NE(lines.find("plane tilt   5.0 dim"), std::string::npos) << lines;
  EXPECT_EQ(lines.find("bbox"), std::string::npos) << lines;
  const std::string text = tables.text(1);
  EXPECT_NE(text.find("1 scenes, 1 flat objects on the sheet, 1 matched (plane)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("rectangle         2 |   0.700 mm"), std::string::npos) << text;
  EXPECT_NE(text.find("0-10 deg       |   0.700 mm (2) |     nan mm (0)"), std::string::npos)
      << text;
}

TEST(MethodTables, AFailedSheetCountsPerLighting) {
  MethodTables tables;
  measure::MeasureReport failed;
  failed.failure = measure::MeasureFailure::kNoReference;
  tables.add(failed, failed, one_card_scene());
  EXPECT_NE(tables.text(1).find("dim             0/1      0.0%"), std::string::npos)
      << tables.text(1);
}

}  // namespace
}  // namespace camruler::eval
