#include "camruler/core/line2d.h"

#include <cmath>
#include <random>

namespace camruler {

std::optional<cv::Point2d> intersect(const Line2d& a, const Line2d& b) {
  const double det = a.direction.x * b.direction.y - a.direction.y * b.direction.x;
  if (std::abs(det) < 1e-12) return std::nullopt;
  const cv::Point2d d = b.point - a.point;
  const double t = (d.x * b.direction.y - d.y * b.direction.x) / det;
  return a.point + t * a.direction;
}

std::optional<Line2d> fit_line_tls(const std::vector<cv::Point2d>& points) {
  if (points.size() < 2) return std::nullopt;
  cv::Point2d mean(0, 0);
  for (const auto& p : points) mean += p;
  mean *= 1.0 / double(points.size());
  double sxx = 0, sxy = 0, syy = 0;
  for (const auto& p : points) {
    const cv::Point2d d = p - mean;
    sxx += d.x * d.x;
    sxy += d.x * d.y;
    syy += d.y * d.y;
  }
  if (sxx + syy < 1e-18) return std::nullopt;
  // Principal direction of the 2x2 scatter matrix.
  const double theta = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  return Line2d{mean, {std::cos(theta), std::sin(theta)}};
}

std::optional<LineFit> fit_line_robust(const std::vector<cv::Point2d>& points,
                                       double inlier_distance) {
  const int n = int(points.size());
  if (n < 2) return std::nullopt;
  std::mt19937 rng(12345);  // fixed: the same points always give the same line
  std::uniform_int_distribution<int> pick(0, n - 1);
  int best_count = -1;
  Line2d best;
  const int iterations = std::min(200, n * (n - 1) / 2 + 1);
  for (int it = 0; it < iterations; ++it) {
    const int i = pick(rng), j = pick(rng);
    const cv::Point2d d = points[j] - points[i];
    const double len = std::hypot(d.x, d.y);
    if (i == j || len < 1e-9) continue;
    const Line2d candidate{points[i], d / len};
    int count = 0;
    for (const auto& p : points) count += std::abs(candidate.signed_distance(p)) <= inlier_distance;
    if (count > best_count) {
      best_count = count;
      best = candidate;
    }
  }
  if (best_count < 2) return std::nullopt;
  LineFit fit;
  fit.line = best;
  for (int round = 0; round < 3; ++round) {
    std::vector<cv::Point2d> inliers;
    fit.inlier.assign(n, 0);
    for (int k = 0; k < n; ++k) {
      if (std::abs(fit.line.signed_distance(points[k])) <= inlier_distance) {
        fit.inlier[k] = 1;
        inliers.push_back(points[k]);
      }
    }
    auto refined = fit_line_tls(inliers);
    if (!refined) return std::nullopt;
    // Keep the direction's sense stable across refits.
    if (refined->direction.dot(fit.line.direction) < 0) refined->direction *= -1.0;
    fit.line = *refined;
  }
  double sum2 = 0;
  fit.inlier_count = 0;
  for (int k = 0; k < n; ++k) {
    const double dist = fit.line.signed_distance(points[k]);
    fit.inlier[k] = std::abs(dist) <= inlier_distance;
    if (fit.inlier[k]) {
      ++fit.inlier_count;
      sum2 += dist * dist;
    }
  }
  if (fit.inlier_count < 2) return std::nullopt;
  fit.rms = std::sqrt(sum2 / fit.inlier_count);
  return fit;
}

}  // namespace camruler
