#include "camruler/detect/detection_metrics.h"

#include <gtest/gtest.h>

namespace camruler::detect {
namespace {

Detection det(double x, double y, double w, double h, float score, int cls = 0) {
  return {cv::Rect2d(x, y, w, h), cls, "class", score};
}
LabeledBox label(double x, double y, double w, double h, int cls = 0) {
  return {cv::Rect2d(x, y, w, h), cls};
}

TEST(Interp, MatchesNumpy) {
  const std::vector<double> xp = {0, 0.5, 0.5, 1}, fp = {1, 1, 0.5, 0};
  EXPECT_DOUBLE_EQ(interp(-1, xp, fp, 7), 7);
  EXPECT_DOUBLE_EQ(interp(0.25, xp, fp, 7), 1);
  EXPECT_DOUBLE_EQ(interp(0.5, xp, fp, 7), 0.5);  // numpy takes the last of equal xp
  EXPECT_DOUBLE_EQ(interp(0.75, xp, fp, 7), 0.25);
  EXPECT_DOUBLE_EQ(interp(1, xp, fp, 7), 0);
}

TEST(DetectionMetrics, PerfectDetectorScoresUltralytics0995) {
  DetectionEvaluator e;
  e.add({det(0, 0, 10, 10, 0.9f), det(50, 50, 20, 10, 0.8f, 1)},
        {label(0, 0, 10, 10), label(50, 50, 20, 10, 1)});
  e.add({det(5, 5, 10, 10, 0.7f)}, {label(5, 5, 10, 10)});
  const DetectionMetrics m = e.compute();
  EXPECT_EQ(m.images, 2);
  EXPECT_EQ(m.labels, 3);
  ASSERT_EQ(m.per_class.size(), 2u);
  EXPECT_NEAR(m.map50, 0.995, 1e-12);
  EXPECT_NEAR(m.map50_95, 0.995, 1e-12);
  EXPECT_NEAR(m.precision, 1, 1e-9);
  EXPECT_NEAR(m.recall, 1, 1e-9);
}

TEST(DetectionMetrics, FalsePositiveHalvesThePrecisionTail) {
  // Recall (0.5, 0.5), precision (1, 0.5): the 101-point area is 0.49 + 0.0075 + 0.125.
  DetectionEvaluator e;
  e.add({det(0, 0, 10, 10, 0.9f), det(100, 100, 10, 10, 0.8f)},
        {label(0, 0, 10, 10), label(40, 0, 10, 10)});
  const DetectionMetrics m = e.compute();
  ASSERT_EQ(m.per_class.size(), 1u);
  EXPECT_NEAR(m.per_class[0].ap50, 0.6225, 1e-9);
  EXPECT_EQ(m.per_class[0].predictions, 2);
}

TEST(DetectionMetrics, LooseBoxCountsOnlyAtLowIouThresholds) {
  // IoU 0.62: correct at 0.50, 0.55, 0.60 of the ten thresholds.
  DetectionEvaluator e;
  e.add({det(0, 0, 10, 6.2, 0.9f)}, {label(0, 0, 10, 10)});
  const DetectionMetrics m = e.compute();
  EXPECT_NEAR(m.map50, 0.995, 1e-12);
  EXPECT_NEAR(m.map50_95, 0.3 * 0.995, 1e-12);
}

TEST(DetectionMetrics, EachLabelMatchesOnePredictionAndClassesMustAgree) {
  DetectionEvaluator e;
  // Two predictions on one label: the higher-scored is the match, the other a false positive.
  // A wrong-class prediction never matches; a class without predictions has AP 0.
  e.add({det(0, 0, 10, 10, 0.9f), det(0, 0, 10, 10, 0.8f), det(30, 30, 5, 5, 0.9f, 1)},
        {label(0, 0, 10, 10), label(30, 30, 5, 5, 2)});
  const DetectionMetrics m = e.compute();
  ASSERT_EQ(m.per_class.size(), 2u);  // classes 0 and 2 have labels; class 1 only predictions
  EXPECT_EQ(m.per_class[0].class_id, 0);
  EXPECT_NEAR(m.per_class[0].ap50, 0.995, 1e-12);  // recall reaches 1 at the first prediction
  EXPECT_EQ(m.per_class[1].class_id, 2);
  EXPECT_EQ(m.per_class[1].ap50, 0);
  EXPECT_NEAR(m.map50, 0.995 / 2, 1e-12);
}

TEST(DetectionMetrics, NothingToEvaluate) {
  DetectionEvaluator e;
  e.add({det(0, 0, 10, 10, 0.9f)}, {});
  const DetectionMetrics m = e.compute();
  EXPECT_TRUE(m.per_class.empty());
  EXPECT_EQ(m.map50, 0);
}

}  // namespace
}  // namespace camruler::detect
