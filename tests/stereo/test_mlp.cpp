#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/mlp.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camruler::stereo {
namespace {

TEST(Mlp, ForwardOfHandSetWeightsIsExact) {
  Mlp net;
  // 1 -> 2 ReLU -> 1: y = 2 * relu(x) + 3 * relu(-x) + 1
  ASSERT_TRUE(net.set_parameters({1, 2, 1}, {{1, -1}, {2, 3}}, {{0, 0}, {1}}));
  EXPECT_DOUBLE_EQ(net.predict({2.0})[0], 5.0);
  EXPECT_DOUBLE_EQ(net.predict({-1.0})[0], 4.0);
  EXPECT_FALSE(net.set_parameters({1, 2, 1}, {{1}, {2, 3}}, {{0, 0}, {1}}));
}

TEST(Mlp, FitsASmoothFunction) {
  // y = sin(2x) and y = x^2 on [-1, 1]: a 1-16-16-2 net with Adam gets close.
  std::vector<std::vector<double>> x, y;
  for (int i = 0; i <= 40; ++i) {
    const double v = -1 + i / 20.0;
    x.push_back({v});
    y.push_back({std::sin(2 * v), v * v});
  }
  Mlp net({1, 16, 16, 2}, 3);
  const double before = net.loss(x, y);
  MlpTrainOptions options;
  options.epochs = 2000;
  options.learning_rate = 3e-3;
  const MlpTrainReport report = net.train(x, y, options);
  EXPECT_LT(report.final_loss, 2e-3);
  EXPECT_LT(report.final_loss, before / 50);
  EXPECT_EQ(report.loss_per_epoch.size(), 2000u);
}

// The paper's kind of data: a reference object of 200 x 150 mm at 500, 650, ..., 2000 mm seen by a
// rig of f = 800 px, B = 75 mm: the network maps d to distance and to lambda = W / w.
std::vector<ReferenceSample> paper_samples(double f, double b) {
  std::vector<ReferenceSample> samples;
  for (int z = 500; z <= 2000; z += 150) {
    ReferenceSample s;
    s.distance_mm = z;
    s.disparity_px = f * b / z;
    s.object_width_mm = 200;
    s.object_height_mm = 150;
    s.box_width_px = 200 * f / z;
    s.box_height_px = 150 * f / z;
    samples.push_back(s);
  }
  return samples;
}

TEST(DistanceModelFit, MlpFitsThePapersReferenceData) {
  const auto samples = paper_samples(800, 75);
  const FitReport report = fit_model(ModelKind::kMlp, samples);
  ASSERT_TRUE(report.ok) << report.reason;
  EXPECT_EQ(report.loss_per_epoch.size(), 1000u);
  EXPECT_LT(report.final_loss, report.loss_per_epoch.front());
  double accuracy = 0;
  for (const ReferenceSample& s : samples) {
    const auto e = report.model.estimate(s.disparity_px, s.box_width_px, s.box_height_px);
    ASSERT_TRUE(e);
    accuracy += accuracy_percent(e->distance_mm, s.distance_mm);
  }
  accuracy /= double(samples.size());
  EXPECT_GT(accuracy, 97.0);
}

TEST(DistanceModelFit, MlpInterpolatesBetweenTheReferenceDistancesToAPercent) {
  // Trained at 500, 650, ..., 2000 mm, measured half-way between (575, 725, ..., 1925 mm): the
  // log-space standardisation makes the 1 / d curves straight lines for the ReLU net, so the
  // accuracy between the reference distances is what it is on them.
  const auto samples = paper_samples(800, 75);
  const FitReport report = fit_model(ModelKind::kMlp, samples);
  ASSERT_TRUE(report.ok) << report.reason;
  EXPECT_TRUE(report.model.log_space);
  double distance = 0, width = 0, worst = 100;
  int n = 0;
  for (double z = 575; z < 2000; z += 150, ++n) {
    const auto e = report.model.estimate(800 * 75 / z, 200 * 800 / z, 150 * 800 / z);
    ASSERT_TRUE(e);
    distance += accuracy_percent(e->distance_mm, z);
    width += accuracy_percent(e->width_mm, 200);
    worst = std::min(worst, accuracy_percent(e->distance_mm, z));
  }
  EXPECT_GT(distance / n, 99.5);
  EXPECT_GT(width / n, 99.5);
  EXPECT_GT(worst, 98.5);
}

TEST(DistanceModelFit, LinearIsExactOnPinholeDataWithADisparityOffset) {
  auto samples = paper_samples(800, 75);
  for (auto& s : samples) s.disparity_px -= 3.0;  // an uncalibrated rig's disparity offset
  const FitReport report = fit_model(ModelKind::kLinear, samples);
  ASSERT_TRUE(report.ok);
  ASSERT_EQ(report.residuals.size(), samples.size());
  for (const FitResidual& r : report.residuals) {
    EXPECT_NEAR(r.distance_error_mm, 0, 1e-6 * r.distance_mm);
    EXPECT_NEAR(r.width_error_mm, 0, 1e-6 * 200);
    EXPECT_NEAR(r.height_error_mm, 0, 1e-6 * 150);
  }
  // Between the reference distances too.
  const auto e = report.model.estimate(800.0 * 75 / 1234 - 3.0, 200.0 * 800 / 1234, 10);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->distance_mm, 1234, 1e-6 * 1234);
  EXPECT_NEAR(e->width_mm, 200, 1e-6 * 200);
}

TEST(DistanceModelFit, RefusesTooFewOrBadSamples) {
  auto samples = paper_samples(800, 75);
  EXPECT_FALSE(fit_model(ModelKind::kMlp, {samples[0], samples[1]}).ok);
  EXPECT_FALSE(fit_model(ModelKind::kLinear, {samples[0], samples[0]}).ok);
  samples[2].disparity_px = 0;
  EXPECT_FALSE(fit_model(ModelKind::kLinear, samples).ok);
  EXPECT_FALSE(fit_model(ModelKind::kPinhole, paper_samples(800, 75)).ok);
}

TEST(DistanceModel, PinholeIsExactAndRefusesNonPositiveDisparity) {
  const DistanceModel m = DistanceModel::pinhole(800, 75);
  const auto e = m.estimate(40, 160, 120);
  ASSERT_TRUE(e);
  EXPECT_DOUBLE_EQ(e->distance_mm, 1500);
  EXPECT_DOUBLE_EQ(e->width_mm, 300);
  EXPECT_DOUBLE_EQ(e->height_mm, 225);
  EXPECT_FALSE(m.estimate(0, 10, 10));
  EXPECT_FALSE(m.estimate(-2, 10, 10));
  EXPECT_FALSE(m.estimate(std::nan(""), 10, 10));
  EXPECT_DOUBLE_EQ(accuracy_percent(98, 100), 98.0);
  EXPECT_DOUBLE_EQ(accuracy_percent(102, 100), 98.0);
}

}  // namespace
}  // namespace camruler::stereo
