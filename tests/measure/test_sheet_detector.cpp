// SheetDetector on generated scenes: corners to sub-pixel accuracy, orientation, gating, and the
// failure reasons a user sees.
#include "camruler/measure/sheet_detector.h"
#include "camruler/synth/scene.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camruler::measure {
namespace {

synth::RenderedScene scene(double tilt_min, double tilt_max, uint64_t seed,
                           std::optional<synth::Lighting> lighting = std::nullopt) {
  synth::RandomSceneOptions o;
  o.min_tilt_deg = tilt_min;
  o.max_tilt_deg = tilt_max;
  o.lighting = lighting;
  return synth::render_scene(synth::random_scene(o, seed));
}

// Largest distance from each true corner to the nearest detected corner (numbering differs:
// the truth's sheet frame may be mirrored with respect to the image).
double corner_error(const SheetDetection& det, const std::array<cv::Point2d, 4>& truth) {
  double worst = 0;
  for (const auto& t : truth) {
    double best = 1e9;
    for (const auto& c : det.corners_in_image) best = std::min(best, cv::norm(c - t));
    worst = std::max(worst, best);
  }
  return worst;
}

TEST(SheetDetector, SubPixelCornersStraightDown) {
  for (uint64_t seed : {11, 12, 13}) {
    const auto s = scene(0, 10, seed, synth::Lighting::kControlled);
    const SheetReport r = detect_sheet(s.bgr, {});
    ASSERT_TRUE(r.sheet) << r.reason;
    EXPECT_LT(corner_error(*r.sheet, s.truth.sheet_corners_in_image[0]), 0.6) << seed;
    EXPECT_GE(r.sheet->confidence, 0.9);
  }
}

TEST(SheetDetector, ObliqueViewsAndAllLightings) {
  uint64_t seed = 40;
  for (synth::Lighting light : synth::kAllLightings) {
    const auto s = scene(30, 50, seed++, light);
    const SheetReport r = detect_sheet(s.bgr, {});
    ASSERT_TRUE(r.sheet) << synth::lighting_name(light) << ": " << r.reason;
    EXPECT_LT(corner_error(*r.sheet, s.truth.sheet_corners_in_image[0]), 1.5)
        << synth::lighting_name(light);
  }
}

TEST(SheetDetector, CornerNumberingFollowsTheSheetFrame) {
  const auto s = scene(35, 50, 77);
  const SheetReport r = detect_sheet(s.bgr, {});
  ASSERT_TRUE(r.sheet);
  // Side 0-1 is the short side, 0-3 the long side, in millimetres on the sheet.
  const auto& H = r.sheet->sheet_from_image;
  const auto& c = r.sheet->corners_in_image;
  EXPECT_NEAR(cv::norm(H(c[1]) - H(c[0])), 210.0, 1e-6);
  EXPECT_NEAR(cv::norm(H(c[3]) - H(c[0])), 297.0, 1e-6);
  // The true long side maps to 297 mm as well (orientation resolved despite foreshortening).
  const auto& t = s.truth.sheet_corners_in_image[0];
  const double d01 = cv::norm(H(t[1]) - H(t[0])), d03 = cv::norm(H(t[3]) - H(t[0]));
  EXPECT_NEAR(std::min(d01, d03), 210.0, 1.0);
  EXPECT_NEAR(std::max(d01, d03), 297.0, 1.0);
}

TEST(SheetDetector, NoSheetInAPlainImage) {
  cv::Mat noise(600, 800, CV_8UC3);
  cv::randu(noise, 20, 90);
  const SheetReport r = detect_sheet(noise, {});
  EXPECT_FALSE(r.sheet);
  EXPECT_NE(r.failure, SheetFailure::kNone);
  EXPECT_FALSE(r.reason.empty());
}

TEST(SheetDetector, WrongReferenceSizeFailsTheGate) {
  // An A4 sheet announced as a square 200 x 200 reference: the proportions do not fit.
  const auto s = scene(0, 5, 21, synth::Lighting::kControlled);
  SheetDetectorOptions o;
  o.reference = *parse_reference_spec("200x200");
  const SheetReport r = detect_sheet(s.bgr, o);
  EXPECT_FALSE(r.sheet);
  EXPECT_EQ(r.failure, SheetFailure::kLowConfidence);
}

}  // namespace
}  // namespace camruler::measure
