#include "camruler/track/kalman_filter.h"

namespace camruler::track {

namespace {
using Mat4 = cv::Matx<double, 4, 4>;
using Mat48 = cv::Matx<double, 4, 8>;
}  // namespace

cv::Vec4d KalmanBoxFilter::measurement_from_box(const cv::Rect2d& box) const {
  const double cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  if (param_ == Parameterization::kXYAH) {
    return {cx, cy, box.height > 0 ? box.width / box.height : 0.0, box.height};
  }
  return {cx, cy, box.width, box.height};
}

cv::Rect2d KalmanBoxFilter::box_from_state(const State& state) const {
  const Vec8& m = state.mean;
  const double h = m[3];
  const double w = param_ == Parameterization::kXYAH ? m[2] * m[3] : m[2];
  return {m[0] - w / 2, m[1] - h / 2, w, h};
}

KalmanBoxFilter::State KalmanBoxFilter::initiate(const cv::Vec4d& z) const {
  State s;
  for (int i = 0; i < 4; ++i) s.mean[i] = z[i];
  const double wp = kStdWeightPosition, wv = kStdWeightVelocity;
  double stddev[8];
  if (param_ == Parameterization::kXYAH) {
    const double h = z[3];
    const double v[8] = {2 * wp * h,  2 * wp * h,  1e-2, 2 * wp * h,
                         10 * wv * h, 10 * wv * h, 1e-5, 10 * wv * h};
    std::copy(v, v + 8, stddev);
  } else {
    const double w = z[2], h = z[3];
    const double v[8] = {2 * wp * w,  2 * wp * h,  2 * wp * w,  2 * wp * h,
                         10 * wv * w, 10 * wv * h, 10 * wv * w, 10 * wv * h};
    std::copy(v, v + 8, stddev);
  }
  s.covariance = Mat8::zeros();
  for (int i = 0; i < 8; ++i) s.covariance(i, i) = stddev[i] * stddev[i];
  return s;
}

void KalmanBoxFilter::predict(State& s) const {
  const double wp = kStdWeightPosition, wv = kStdWeightVelocity;
  double q[8];
  if (param_ == Parameterization::kXYAH) {
    const double h = s.mean[3];
    const double v[8] = {wp * h, wp * h, 1e-2, wp * h, wv * h, wv * h, 1e-5, wv * h};
    std::copy(v, v + 8, q);
  } else {
    const double w = s.mean[2], h = s.mean[3];
    const double v[8] = {wp * w, wp * h, wp * w, wp * h, wv * w, wv * h, wv * w, wv * h};
    std::copy(v, v + 8, q);
  }
  // F = [I I; 0 I]: written out instead of two 8x8 products, this is the hot path.
  for (int i = 0; i < 4; ++i) s.mean[i] += s.mean[i + 4];
  Mat8& P = s.covariance;
  // P' = F P F^T: rows then columns.
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 8; ++j) P(i, j) += P(i + 4, j);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 4; ++j) P(i, j) += P(i, j + 4);
  for (int i = 0; i < 8; ++i) P(i, i) += q[i] * q[i];
}

void KalmanBoxFilter::update(State& s, const cv::Vec4d& z) const {
  const double wp = kStdWeightPosition;
  double r[4];
  if (param_ == Parameterization::kXYAH) {
    const double h = s.mean[3];
    r[0] = wp * h, r[1] = wp * h, r[2] = 1e-1, r[3] = wp * h;
  } else {
    const double w = s.mean[2], h = s.mean[3];
    r[0] = wp * w, r[1] = wp * h, r[2] = wp * w, r[3] = wp * h;
  }
  // H = [I 0]: the projected covariance is the top-left block, P H^T the left 8x4 block.
  Mat4 S;
  cv::Matx<double, 8, 4> PHt;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 4; ++j) PHt(i, j) = s.covariance(i, j);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) S(i, j) = s.covariance(i, j);
  for (int i = 0; i < 4; ++i) S(i, i) += r[i] * r[i];
  const Mat4 S_inv = S.inv(cv::DECOMP_CHOLESKY);
  const cv::Matx<double, 8, 4> K = PHt * S_inv;
  cv::Vec4d innovation;
  for (int i = 0; i < 4; ++i) innovation[i] = z[i] - s.mean[i];
  s.mean += K * innovation;
  // P - K S K^T = P - K (P H^T)^T
  s.covariance -= K * PHt.t();
}

void KalmanBoxFilter::apply_affine(State& s, const cv::Matx23d& T) const {
  const cv::Matx22d A(T(0, 0), T(0, 1), T(1, 0), T(1, 1));
  Mat8 R = Mat8::zeros();
  for (int b = 0; b < 4; ++b)
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) R(2 * b + i, 2 * b + j) = A(i, j);
  s.mean = R * s.mean;
  s.mean[0] += T(0, 2);
  s.mean[1] += T(1, 2);
  s.covariance = R * s.covariance * R.t();
}

}  // namespace camruler::track
