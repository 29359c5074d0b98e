#include "camruler/measure/disc_rim_circle.h"

#include <algorithm>
#include <cmath>

namespace camruler::measure {
namespace {

// The circle through three points; nullopt when they are (nearly) on a line.
std::optional<RimCircle> circle_through(const cv::Point2d& a, const cv::Point2d& b,
                                        const cv::Point2d& c) {
  const double d = 2 * (a.x * (b.y - c.y) + b.x * (c.y - a.y) + c.x * (a.y - b.y));
  if (std::abs(d) < 1e-9) return std::nullopt;
  const double a2 = a.dot(a), b2 = b.dot(b), c2 = c.dot(c);
  RimCircle circle;
  circle.center = {(a2 * (b.y - c.y) + b2 * (c.y - a.y) + c2 * (a.y - b.y)) / d,
                   (a2 * (c.x - b.x) + b2 * (a.x - c.x) + c2 * (b.x - a.x)) / d};
  circle.radius = cv::norm(a - circle.center);
  return circle;
}

// Least-squares (algebraic) circle through the points: x^2 + y^2 + D x + E y + F = 0.
std::optional<RimCircle> least_squares_circle(const std::vector<cv::Point2d>& points) {
  if (points.size() < 3) return std::nullopt;
  cv::Point2d mean;
  for (const auto& p : points) mean += p;
  mean /= double(points.size());
  cv::Matx33d A = cv::Matx33d::zeros();
  cv::Vec3d b(0, 0, 0);
  for (const auto& q : points) {
    const cv::Point2d p = q - mean;  // centred, for conditioning
    const cv::Vec3d row(p.x, p.y, 1);
    const double rhs = -(p.x * p.x + p.y * p.y);
    A += row * row.t();
    b += row * rhs;
  }
  cv::Vec3d x;
  if (!cv::solve(A, b, x, cv::DECOMP_CHOLESKY)) return std::nullopt;
  RimCircle circle;
  circle.center = mean + cv::Point2d(-x[0] / 2, -x[1] / 2);
  const double r2 = (x[0] * x[0] + x[1] * x[1]) / 4 - x[2];
  if (!(r2 > 0)) return std::nullopt;
  circle.radius = std::sqrt(r2);
  return circle;
}

// The band around a circle of `radius` px within which an outline point follows it: sub-pixel
// edges scatter a few tenths of a pixel, and a slightly tilted disc's ellipse departs from its
// circle by up to (1 - cos tilt) of the radius.
double inlier_band(double radius) {
  return std::max(1.0, 0.006 * radius);
}

std::vector<cv::Point2d> inliers_of(const RimCircle& c, const std::vector<cv::Point2d>& outline) {
  const double band = inlier_band(c.radius);
  std::vector<cv::Point2d> in;
  for (const auto& p : outline)
    if (std::abs(cv::norm(p - c.center) - c.radius) <= band) in.push_back(p);
  return in;
}

}  // namespace

std::optional<RimCircle> fit_rim_circle(const std::vector<cv::Point2d>& outline_px) {
  const size_t n = outline_px.size();
  if (n < 12) return std::nullopt;
  // Deterministic hypotheses: triples spanning arcs of 3/8 to 3/4 of the outline at 64 starts,
  // so that some triple lies wholly on the part of the rim that no shadow touches.
  std::optional<RimCircle> best;
  size_t best_count = 0;
  for (const double span : {0.1875, 0.25, 0.3333, 0.375}) {
    const size_t step = std::max<size_t>(1, size_t(span * double(n)));
    for (size_t k = 0; k < 64; ++k) {
      const size_t i = k * n / 64;
      const auto c =
          circle_through(outline_px[i], outline_px[(i + step) % n], outline_px[(i + 2 * step) % n]);
      if (!c) continue;
      const size_t count = inliers_of(*c, outline_px).size();
      if (count > best_count) best_count = count, best = c;
    }
  }
  if (!best || best_count < n / 3) return std::nullopt;
  // Two refinements: least squares on the inliers, inliers again.
  RimCircle circle = *best;
  std::vector<cv::Point2d> in = inliers_of(circle, outline_px);
  for (int iter = 0; iter < 2; ++iter) {
    const auto refined = least_squares_circle(in);
    if (!refined) break;
    auto refined_in = inliers_of(*refined, outline_px);
    if (refined_in.size() < in.size()) break;
    circle = *refined;
    in = std::move(refined_in);
  }
  double sum2 = 0;
  for (const auto& p : in) {
    const double r = cv::norm(p - circle.center) - circle.radius;
    sum2 += r * r;
  }
  circle.inlier_fraction = double(in.size()) / double(n);
  circle.rms_px = std::sqrt(sum2 / std::max<size_t>(1, in.size()));
  circle.inliers = std::move(in);
  return circle;
}

}  // namespace camruler::measure
