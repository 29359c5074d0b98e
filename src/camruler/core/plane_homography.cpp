#include "camruler/core/plane_homography.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace camruler {

PlaneHomography::PlaneHomography(const cv::Matx33d& b_from_a)
    : b_from_a_(b_from_a * (1.0 / b_from_a(2, 2))), a_from_b_(b_from_a.inv()) {
  a_from_b_ *= 1.0 / a_from_b_(2, 2);
}

std::optional<PlaneHomography> PlaneHomography::from_points(const std::array<cv::Point2d, 4>& a,
                                                            const std::array<cv::Point2d, 4>& b) {
  // Direct solution of the 8x8 system in double precision (cv::getPerspectiveTransform
  // works in float for its inputs).
  cv::Matx<double, 8, 8> A;
  cv::Matx<double, 8, 1> rhs;
  for (int i = 0; i < 4; ++i) {
    const double x = a[i].x, y = a[i].y, u = b[i].x, v = b[i].y;
    const double r0[8] = {x, y, 1, 0, 0, 0, -u * x, -u * y};
    const double r1[8] = {0, 0, 0, x, y, 1, -v * x, -v * y};
    for (int j = 0; j < 8; ++j) {
      A(2 * i, j) = r0[j];
      A(2 * i + 1, j) = r1[j];
    }
    rhs(2 * i) = u;
    rhs(2 * i + 1) = v;
  }
  cv::Matx<double, 8, 1> h;
  if (!cv::solve(A, rhs, h, cv::DECOMP_LU)) return std::nullopt;
  cv::Matx33d H(h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0);
  if (std::abs(cv::determinant(H)) < 1e-15) return std::nullopt;
  return PlaneHomography(H);
}

cv::Point2d PlaneHomography::operator()(const cv::Point2d& a) const {
  const cv::Vec3d p = b_from_a_ * cv::Vec3d(a.x, a.y, 1.0);
  return {p[0] / p[2], p[1] / p[2]};
}

std::vector<cv::Point2d> PlaneHomography::map(const std::vector<cv::Point2d>& a) const {
  std::vector<cv::Point2d> b;
  b.reserve(a.size());
  for (const auto& p : a) b.push_back((*this)(p));
  return b;
}

PlaneHomography PlaneHomography::inverse() const {
  return PlaneHomography(a_from_b_);
}

double PlaneHomography::local_scale(const cv::Point2d& a) const {
  const double eps = 0.5;
  const cv::Point2d p0 = (*this)(a), px = (*this)(a + cv::Point2d(eps, 0)),
                    py = (*this)(a + cv::Point2d(0, eps));
  const cv::Point2d dx = (px - p0) / eps, dy = (py - p0) / eps;
  return std::sqrt(std::abs(dx.x * dy.y - dx.y * dy.x));
}

}  // namespace camruler
