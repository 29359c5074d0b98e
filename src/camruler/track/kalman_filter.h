// The constant-velocity Kalman filter of ByteTrack and BoT-SORT on image boxes.
//
// State (8): a box measurement m (4) and its velocity per frame (4). Two parameterizations,
// as in Ultralytics' ultralytics/trackers/utils/kalman_filter.py:
//   kXYAH (ByteTrack): m = centre x, centre y, aspect ratio w / h, height h
//   kXYWH (BoT-SORT):  m = centre x, centre y, width w, height h
// Process and measurement noise scale with the box size: standard deviations are
// std_weight_position (1/20) and std_weight_velocity (1/160) times h (XYAH) or w / h (XYWH).
//
//   KalmanBoxFilter kf(KalmanBoxFilter::Parameterization::kXYWH);
//   KalmanBoxFilter::State s = kf.initiate(kf.measurement_from_box(box));
//   kf.predict(s);                                  // one frame ahead
//   kf.update(s, kf.measurement_from_box(next_box));
//   cv::Rect2d filtered = kf.box_from_state(s);
#pragma once

#include <opencv2/core.hpp>

namespace camruler::track {

class KalmanBoxFilter {
 public:
  enum class Parameterization { kXYAH, kXYWH };
  using Vec8 = cv::Vec<double, 8>;
  using Mat8 = cv::Matx<double, 8, 8>;
  struct State {
    Vec8 mean;
    Mat8 covariance;
  };

  explicit KalmanBoxFilter(Parameterization parameterization) : param_(parameterization) {}
  Parameterization parameterization() const { return param_; }

  cv::Vec4d measurement_from_box(const cv::Rect2d& box_in_image) const;
  cv::Rect2d box_from_state(const State& state) const;

  // A new track at a measurement: zero velocity, large velocity uncertainty.
  State initiate(const cv::Vec4d& measurement) const;
  // One frame of constant-velocity motion.
  void predict(State& state) const;
  // Corrects with a measurement.
  void update(State& state, const cv::Vec4d& measurement) const;
  // Applies an image transform x' = A x + t (camera-motion compensation, a 2x3 affine) to the
  // state: positions and velocities of (x, y) and (w, h) are multiplied by A, t is added to the
  // centre, covariance becomes R P R^T with R = blockdiag(A, A, A, A) (as Ultralytics'
  // multi_gmc; for XYAH it rotates (a, h) too, which is only right for pure translation).
  void apply_affine(State& state, const cv::Matx23d& transform) const;

  static constexpr double kStdWeightPosition = 1.0 / 20;
  static constexpr double kStdWeightVelocity = 1.0 / 160;

 private:
  Parameterization param_;
};

}  // namespace camruler::track
