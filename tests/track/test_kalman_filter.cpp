#include "camruler/track/kalman_filter.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

namespace camruler::track {
namespace {

using P = KalmanBoxFilter::Parameterization;

// The textbook Kalman equations with dense matrices, to check the hand-unrolled fast path.
struct DenseReference {
  cv::Mat mean, cov;
  static cv::Mat F() {
    cv::Mat f = cv::Mat::eye(8, 8, CV_64F);
    for (int i = 0; i < 4; ++i) f.at<double>(i, i + 4) = 1;
    return f;
  }
  static cv::Mat H() { return cv::Mat::eye(4, 8, CV_64F); }
  void predict(const double q[8]) {
    cv::Mat Q = cv::Mat::zeros(8, 8, CV_64F);
    for (int i = 0; i < 8; ++i) Q.at<double>(i, i) = q[i] * q[i];
    mean = F() * mean;
    cov = F() * cov * F().t() + Q;
  }
  void update(const cv::Mat& z, const double r[4]) {
    cv::Mat R = cv::Mat::zeros(4, 4, CV_64F);
    for (int i = 0; i < 4; ++i) R.at<double>(i, i) = r[i] * r[i];
    const cv::Mat S = H() * cov * H().t() + R;
    const cv::Mat K = cov * H().t() * S.inv();
    mean = mean + K * (z - H() * mean);
    cov = (cv::Mat::eye(8, 8, CV_64F) - K * H()) * cov;
  }
};

TEST(KalmanBoxFilter, BoxMeasurementRoundTripIsExact) {
  for (P p : {P::kXYAH, P::kXYWH}) {
    KalmanBoxFilter kf(p);
    const cv::Rect2d box(12.5, -3.25, 40, 80);
    const KalmanBoxFilter::State s = kf.initiate(kf.measurement_from_box(box));
    const cv::Rect2d back = kf.box_from_state(s);
    EXPECT_DOUBLE_EQ(back.x, box.x);
    EXPECT_DOUBLE_EQ(back.y, box.y);
    EXPECT_DOUBLE_EQ(back.width, box.width);
    EXPECT_DOUBLE_EQ(back.height, box.height);
    for (int i = 4; i < 8; ++i) EXPECT_EQ(s.mean[i], 0.0);
  }
}

TEST(KalmanBoxFilter, MatchesDenseEquationsXYWH) {
  KalmanBoxFilter kf(P::kXYWH);
  const cv::Vec4d z0(100, 50, 40, 60);
  KalmanBoxFilter::State s = kf.initiate(z0);
  DenseReference ref{cv::Mat(8, 1, CV_64F, s.mean.val).clone(), cv::Mat(s.covariance).clone()};
  const double wp = KalmanBoxFilter::kStdWeightPosition, wv = KalmanBoxFilter::kStdWeightVelocity;
  for (int k = 1; k <= 5; ++k) {
    const double w = s.mean[2], h = s.mean[3];
    const double q[8] = {wp * w, wp * h, wp * w, wp * h, wv * w, wv * h, wv * w, wv * h};
    kf.predict(s);
    ref.predict(q);
    const cv::Vec4d z(100 + 3 * k, 50 - 2 * k, 40 + 0.5 * k, 60);
    const double r[4] = {wp * s.mean[2], wp * s.mean[3], wp * s.mean[2], wp * s.mean[3]};
    kf.update(s, z);
    ref.update(cv::Mat(z).clone(), r);
    for (int i = 0; i < 8; ++i) {
      EXPECT_NEAR(s.mean[i], ref.mean.at<double>(i), 1e-9) << "step " << k << " mean " << i;
      for (int j = 0; j < 8; ++j)
        EXPECT_NEAR(s.covariance(i, j), ref.cov.at<double>(i, j), 1e-9)
            << "step " << k << " cov " << i << "," << j;
    }
  }
}

TEST(KalmanBoxFilter, LearnsConstantVelocity) {
  for (P p : {P::kXYAH, P::kXYWH}) {
    KalmanBoxFilter kf(p);
    cv::Rect2d box(10, 20, 30, 60);
    KalmanBoxFilter::State s = kf.initiate(kf.measurement_from_box(box));
    for (int k = 0; k < 40; ++k) {
      kf.predict(s);
      box.x += 4;
      box.y -= 1.5;
      kf.update(s, kf.measurement_from_box(box));
    }
    EXPECT_NEAR(s.mean[4], 4.0, 0.05);
    EXPECT_NEAR(s.mean[5], -1.5, 0.05);
    // Prediction without a measurement continues the motion.
    kf.predict(s);
    const cv::Rect2d predicted = kf.box_from_state(s);
    EXPECT_NEAR(predicted.x, box.x + 4, 0.3);
    EXPECT_NEAR(predicted.y, box.y - 1.5, 0.3);
    EXPECT_NEAR(predicted.width, 30, 0.1);
    EXPECT_NEAR(predicted.height, 60, 0.1);
  }
}

TEST(KalmanBoxFilter, PredictGrowsAndUpdateShrinksUncertainty) {
  KalmanBoxFilter kf(P::kXYAH);
  KalmanBoxFilter::State s = kf.initiate({0, 0, 0.5, 100});
  const double t0 = cv::trace(s.covariance);
  kf.predict(s);
  const double t1 = cv::trace(s.covariance);
  kf.update(s, {0, 0, 0.5, 100});
  const double t2 = cv::trace(s.covariance);
  EXPECT_GT(t1, t0);
  EXPECT_LT(t2, t1);
}

TEST(KalmanBoxFilter, AffineTranslationMovesTheBoxOnly) {
  KalmanBoxFilter kf(P::kXYWH);
  KalmanBoxFilter::State s = kf.initiate({100, 100, 20, 40});
  s.mean[4] = 2;
  const KalmanBoxFilter::State before = s;
  kf.apply_affine(s, cv::Matx23d(1, 0, 7.5, 0, 1, -3));
  EXPECT_DOUBLE_EQ(s.mean[0], 107.5);
  EXPECT_DOUBLE_EQ(s.mean[1], 97);
  EXPECT_DOUBLE_EQ(s.mean[2], 20);
  EXPECT_DOUBLE_EQ(s.mean[4], 2);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) EXPECT_DOUBLE_EQ(s.covariance(i, j), before.covariance(i, j));
  // A 2x zoom doubles positions, sizes and velocities.
  kf.apply_affine(s, cv::Matx23d(2, 0, 0, 0, 2, 0));
  EXPECT_DOUBLE_EQ(s.mean[0], 215);
  EXPECT_DOUBLE_EQ(s.mean[2], 40);
  EXPECT_DOUBLE_EQ(s.mean[4], 4);
  EXPECT_DOUBLE_EQ(s.covariance(0, 0), 4 * before.covariance(0, 0));
}

}  // namespace
}  // namespace camruler::track
