// The generated stereo experiment (eval/stereo_synthetic_evaluation.h) on a few distances: with
// the rig's exact calibration, pinhole and linear land within a few percent of the truth.
#include "camruler/eval/stereo_synthetic_evaluation.h"

#include <gtest/gtest.h>

namespace camruler {
namespace {

TEST(SyntheticEvaluation, FewDistancesCalibratedAreAccurate) {
  eval::SyntheticStereoOptions options;
  options.reference_distances_mm = {500, 800, 1100, 1400, 1700, 2000};
  options.test_distances_mm = {650, 1550};
  options.fit.mlp.epochs = 200;
  const eval::SyntheticStereoReport report = eval::evaluate_synthetic_stereo(options);
  ASSERT_TRUE(report.ok) << report.reason;
  ASSERT_EQ(report.objects.size(), 6u);
  for (const auto& obj : report.objects) {
    ASSERT_TRUE(obj.matched) << obj.reason;
    for (int m : {0, 1}) {  // pinhole and linear
      ASSERT_TRUE(obj.estimates[size_t(m)]);
      EXPECT_NEAR(obj.estimates[size_t(m)]->distance_mm, obj.distance_mm, 0.03 * obj.distance_mm);
      EXPECT_NEAR(obj.estimates[size_t(m)]->width_mm, obj.width_mm, 0.06 * obj.width_mm);
    }
  }
}

}  // namespace
}  // namespace camruler
