#include "camruler/stereo/slanted_disparity.h"

#include <algorithm>
#include <cmath>

namespace camruler::stereo {

std::optional<DisparityLine> fit_disparity_line(const std::vector<cv::Point2d>& at,
                                                const std::vector<double>& d,
                                                double (*tolerance)(double)) {
  const size_t n = d.size();
  if (n < 6) return std::nullopt;
  DisparityLine best;
  auto count = [&](double a, double c, std::vector<bool>* flags) {
    int k = 0;
    for (size_t i = 0; i < n; ++i) {
      const double fit = a * at[i].x + c;
      const bool in = std::abs(d[i] - fit) <= tolerance(fit);
      k += in;
      if (flags) (*flags)[i] = in;
    }
    return k;
  };
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      if (std::abs(at[i].x - at[j].x) < 1) continue;  // one column: no slope
      const double a = (d[j] - d[i]) / (at[j].x - at[i].x), c = d[i] - a * at[i].x;
      const int k = count(a, c, nullptr);
      if (k > best.inliers) best = {a, c, k, {}};
    }
  if (best.inliers < 6) return std::nullopt;
  for (int round = 0; round < 2; ++round) {
    best.inlier.assign(n, false);
    count(best.a, best.c, &best.inlier);
    double su = 0, sd = 0, suu = 0, sud = 0, m = 0;
    for (size_t i = 0; i < n; ++i)
      if (best.inlier[i]) {
        su += at[i].x, sd += d[i], suu += at[i].x * at[i].x, sud += at[i].x * d[i], ++m;
      }
    const double den = m * suu - su * su;
    if (m < 2 || std::abs(den) < 1e-9) break;
    best.a = (m * sud - su * sd) / den;
    best.c = (sd - best.a * su) / m;
  }
  best.inlier.assign(n, false);
  best.inliers = count(best.a, best.c, &best.inlier);
  return best;
}

double median_over_slanted_object(std::vector<double> fitted) {
  std::sort(fitted.begin(), fitted.end());
  const double d_max = fitted.back();
  if (!(d_max > 0)) return d_max;
  double total = 0;
  for (double d : fitted) total += std::clamp(d / d_max, 0.0, 1.0);
  double sum = 0;
  for (double d : fitted) {
    sum += std::clamp(d / d_max, 0.0, 1.0);
    if (sum >= total / 2) return d;
  }
  return d_max;
}

}  // namespace camruler::stereo
