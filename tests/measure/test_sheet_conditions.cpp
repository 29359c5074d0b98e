// Sheet finding under the conditions of synth/sheet_condition_scene.h, on rendered scenes: a cast
// shadow across a side, two adjacent corners hidden by tall cans at 40-50 degrees, an object
// over a corner and most of a side, high-ISO grain. Each condition: the sheet is found with its
// corners right in most scenes, and never confidently with a corner wrong.
#include "camruler/measure/sheet_detector.h"
#include "camruler/measure/sheet_quad.h"
#include "camruler/synth/sheet_condition_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace camruler::measure {
namespace {

// A corner this far off (fraction of the sheet's diagonal) makes a wrong sheet.
constexpr double kWrongCorner = 0.01;

struct ConditionScore {
  int found = 0, wrong = 0, scenes = 0;
  std::string failures;  // seeds not found, for the failure message
};

ConditionScore score(synth::SheetCondition condition, double tilt_min, double tilt_max,
                     uint64_t first_seed, int scenes) {
  ConditionScore s;
  synth::RandomSceneOptions options;
  options.width = 1280;
  options.height = 960;
  options.min_tilt_deg = tilt_min;
  options.max_tilt_deg = tilt_max;
  for (uint64_t seed = first_seed; seed < first_seed + scenes; ++seed) {
    const synth::SceneSpec spec = synth::sheet_condition_scene(condition, options, seed);
    const synth::RenderedScene scene = synth::render_scene(spec);
    const SheetReport report = detect_sheet(scene.bgr, SheetDetectorOptions{});
    ++s.scenes;
    if (!report.sheet) {
      s.failures += ' ';
      s.failures += std::to_string(seed);
      continue;
    }
    const auto& truth = scene.truth.sheet_corners_in_image.front();
    const ImageQuad t{truth[0], truth[1], truth[2], truth[3]};
    const double off = max_corner_distance(t, report.sheet->corners_in_image);
    if (off > kWrongCorner * quad_diagonal(t)) {
      ++s.wrong;
      s.failures += ' ';
      s.failures += std::to_string(seed);
      s.failures += "(wrong)";
    } else {
      ++s.found;
    }
  }
  return s;
}

// Eight scenes of the condition from `first_seed`: none wrong, at least `min_found` found.
void expect_found(synth::SheetCondition condition, double tilt_min, double tilt_max,
                  uint64_t first_seed, int min_found) {
  const ConditionScore s = score(condition, tilt_min, tilt_max, first_seed, 8);
  EXPECT_EQ(s.wrong, 0) << synth::sheet_condition_name(condition) << ":" << s.failures;
  EXPECT_GE(s.found, min_found) << synth::sheet_condition_name(condition)
                                << " not found:" << s.failures;
}

TEST(SheetConditions, ShadowAcrossASide) {
  expect_found(synth::SheetCondition::kShadowOverSide, 0, 35, 100, 6);
}

TEST(SheetConditions, TwoAdjacentCornersUnderTallCans) {
  expect_found(synth::SheetCondition::kTallObjectsOverCorners, 40, 50, 200, 6);
}

TEST(SheetConditions, ObjectOverACornerAndMostOfASide) {
  // Half of them for now: a side covered over 60-85 % next to a covered corner is completed only
  // when the stub left beside the other corner is clean (sheet_hidden_side.h).
  expect_found(synth::SheetCondition::kObjectOverCornerAndSide, 0, 35, 300, 4);
}

TEST(SheetConditions, HighIsoGrain) {
  expect_found(synth::SheetCondition::kHighIsoGrain, 0, 35, 400, 8);
}

}  // namespace
}  // namespace camruler::measure
