// A homography between two planes, stored with its inverse, named by its frames:
// `PlaneHomography sheet_from_image` maps image pixels to sheet millimetres, x_b = H * x_a in
// homogeneous coordinates.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <vector>

namespace camruler {

class PlaneHomography {
 public:
  PlaneHomography() = default;
  explicit PlaneHomography(const cv::Matx33d& b_from_a);

  // The homography taking the four points `a` to the four points `b` (exact), nullopt if three
  // of them are collinear.
  static std::optional<PlaneHomography> from_points(const std::array<cv::Point2d, 4>& a,
                                                    const std::array<cv::Point2d, 4>& b);

  cv::Point2d operator()(const cv::Point2d& a) const;
  std::vector<cv::Point2d> map(const std::vector<cv::Point2d>& a) const;
  PlaneHomography inverse() const;
  const cv::Matx33d& matrix() const { return b_from_a_; }
  // Local scale: units of b per unit of a around point a (sqrt of the Jacobian determinant).
  double local_scale(const cv::Point2d& a) const;

 private:
  cv::Matx33d b_from_a_ = cv::Matx33d::eye();
  cv::Matx33d a_from_b_ = cv::Matx33d::eye();
};

}  // namespace camruler
