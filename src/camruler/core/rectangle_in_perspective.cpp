#include "camruler/core/rectangle_in_perspective.h"

#include <algorithm>
#include <cmath>

namespace camruler {
namespace {

std::optional<RectangleInPerspective> evaluate(const cv::Matx33d& H, const cv::Point2d& c,
                                               double aspect, double f) {
  // K^-1 h for K = [f 0 cx; 0 f cy; 0 0 1].
  auto axis = [&](int col) {
    const double z = H(2, col);
    return cv::Vec3d((H(0, col) - c.x * z) / f, (H(1, col) - c.y * z) / f, z);
  };
  const cv::Vec3d r1 = axis(0), r2 = axis(1);
  const double n1 = cv::norm(r1), n2 = cv::norm(r2);
  if (!(n1 > 0) || !(n2 > 0)) return std::nullopt;
  RectangleInPerspective out;
  out.focal_px = f;
  out.axis_ratio = n2 / n1;
  const double ratio = std::max(out.axis_ratio, 1.0 / out.axis_ratio);
  out.aspect_error = std::abs(std::log(ratio / aspect));
  const double cosine = std::clamp(r1.dot(r2) / (n1 * n2), -1.0, 1.0);
  out.angle_error = std::abs(std::acos(cosine) - CV_PI / 2);
  out.error = std::hypot(out.aspect_error, out.angle_error);
  return out;
}

}  // namespace

std::optional<RectangleInPerspective> fit_rectangle_in_perspective(
    const cv::Matx33d& image_from_unit_square, const cv::Point2d& principal_point, double aspect,
    double min_focal_px, double max_focal_px) {
  if (!(min_focal_px > 0) || !(max_focal_px >= min_focal_px) || !(aspect >= 1)) return std::nullopt;
  constexpr int kGrid = 48;
  const double log_min = std::log(min_focal_px), log_max = std::log(max_focal_px);
  std::optional<RectangleInPerspective> best;
  int best_k = 0;
  for (int k = 0; k <= kGrid; ++k) {
    const double f = std::exp(log_min + (log_max - log_min) * k / kGrid);
    auto r = evaluate(image_from_unit_square, principal_point, aspect, f);
    if (r && (!best || r->error < best->error)) best = r, best_k = k;
  }
  if (!best) return std::nullopt;
  // Golden-section refinement within the neighbouring grid cells.
  double lo = log_min + (log_max - log_min) * std::max(0, best_k - 1) / kGrid;
  double hi = log_min + (log_max - log_min) * std::min(kGrid, best_k + 1) / kGrid;
  for (int it = 0; it < 30; ++it) {
    const double m1 = lo + 0.382 * (hi - lo), m2 = lo + 0.618 * (hi - lo);
    auto r1 = evaluate(image_from_unit_square, principal_point, aspect, std::exp(m1));
    auto r2 = evaluate(image_from_unit_square, principal_point, aspect, std::exp(m2));
    if (!r1 || !r2) break;
    if (r1->error < r2->error)
      hi = m2;
    else
      lo = m1;
  }
  auto refined =
      evaluate(image_from_unit_square, principal_point, aspect, std::exp(0.5 * (lo + hi)));
  if (refined && refined->error < best->error) best = refined;
  return best;
}

}  // namespace camruler
