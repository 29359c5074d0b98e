// The text and file-name outputs of `camruler measure`: the table, per-photo output names and the
// --json document of a batch.
#include "camruler/io/measure_json.h"
#include "camruler/io/measure_outputs.h"
#include "camruler/io/measure_table.h"

#include <gtest/gtest.h>

namespace camruler::io {
namespace {

measure::MeasureReport one_card_report() {
  measure::MeasureReport r;
  r.reference.name = "letter";
  measure::SheetDetection sheet;
  sheet.confidence = 0.694;
  r.sheet = sheet;
  measure::ObjectMeasurement o;
  o.id = 1;
  o.metrics.length_mm = 85.61;
  o.metrics.width_mm = 53.96;
  o.metrics.extent_x_mm = 85.7;
  o.metrics.extent_y_mm = 54.0;
  o.metrics.diagonal_mm = 101.2;
  o.metrics.area_mm2 = 4620.5;
  o.uncertainty_mm = 0.25;
  o.touches_image_border = true;
  r.objects.push_back(o);
  r.notes.push_back("a note");
  return r;
}

TEST(MeasureTableText, OneHeaderOneRowPerObjectThenTheNotes) {
  const std::string text =
      measure_table_text("card.jpg", one_card_report(), LengthUnit::kMillimetre);
  EXPECT_EQ(
      text,
      "card.jpg: letter found (confidence 0.69), 1 object(s), method plane\n"
      "   id     length     width  extent_x  extent_y  diagonal        area        +-  flags\n"
      "    1       85.6      54.0      85.7      54.0     101.2      4620.5       0.2  cut-off \n"
      "  (lengths in mm, area in mm^2)\n"
      "  note: a note\n");
}

TEST(MeasureTableText, NoObjectsIsTheHeadlineAlone) {
  measure::MeasureReport r = one_card_report();
  r.objects.clear();
  EXPECT_EQ(measure_table_text("x.jpg", r, LengthUnit::kInch),
            "x.jpg: letter found (confidence 0.69), 0 object(s), method plane\n");
}

TEST(OutputPathForImage, OnePhotoKeepsThePathSeveralGetTheirStem) {
  EXPECT_EQ(output_path_for_image("out/a.svg", "photos/IMG_1.jpg", 1), "out/a.svg");
  EXPECT_EQ(output_path_for_image("out/a.svg", "photos/IMG_1.jpg", 3), "out/a_IMG_1.svg");
  EXPECT_EQ(output_path_for_image("", "photos/IMG_1.jpg", 3), "");
}

TEST(MeasureBatchJson, OneResultIsItselfSeveralAreListed) {
  const nlohmann::json bad = measure_unreadable_json("gone.jpg", "gone.jpg: cannot open the file");
  EXPECT_EQ(bad["error"]["code"], "unreadable_input");
  EXPECT_EQ(bad["image"]["name"], "gone.jpg");
  nlohmann::json results = nlohmann::json::array({bad});
  EXPECT_EQ(measure_batch_json(results), bad);
  results.push_back(bad);
  const nlohmann::json doc = measure_batch_json(results);
  EXPECT_EQ(doc["schema"], kMeasureSchema);
  EXPECT_EQ(doc["results"].size(), 2u);
}

}  // namespace
}  // namespace camruler::io
