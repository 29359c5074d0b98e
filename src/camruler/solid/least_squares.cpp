#include "camruler/solid/least_squares.h"

#include <opencv2/core.hpp>

#include <algorithm>

namespace camruler::solid {

double sum_of_squares(const std::vector<double>& r) {
  double s = 0;
  for (double v : r) s += v * v;
  return s;
}

namespace {

// Central-difference Jacobian at x; false when a probe is not admissible.
bool jacobian(const ResidualFunction& residuals, const std::vector<double>& x,
              const std::vector<double>& steps, int n, cv::Mat& j) {
  const int params = int(x.size());
  j.create(n, params, CV_64F);
  for (int p = 0; p < params; ++p) {
    std::vector<double> xp = x, xm = x;
    xp[size_t(p)] += steps[size_t(p)];
    xm[size_t(p)] -= steps[size_t(p)];
    std::vector<double> rp, rm;
    if (!residuals(xp, rp) || !residuals(xm, rm)) return false;
    if (int(rp.size()) != n || int(rm.size()) != n) return false;
    for (int i = 0; i < n; ++i)
      j.at<double>(i, p) = (rp[size_t(i)] - rm[size_t(i)]) / (2 * steps[size_t(p)]);
  }
  return true;
}

void minimise(const ResidualFunction& residuals, const std::vector<double>& steps,
              int max_iterations, std::vector<double>& x, std::vector<double>& r, double& cost) {
  const int params = int(x.size());
  double lambda = 1e-2;
  for (int iter = 0; iter < max_iterations; ++iter) {
    const int n = int(r.size());
    cv::Mat j;
    if (!jacobian(residuals, x, steps, n, j)) break;
    const cv::Mat rv(n, 1, CV_64F, r.data());
    const cv::Mat jtj = j.t() * j, jtr = j.t() * rv;
    bool improved = false;
    for (int tries = 0; tries < 8; ++tries) {
      cv::Mat a = jtj.clone();
      for (int p = 0; p < params; ++p)
        a.at<double>(p, p) *= (1 + lambda), a.at<double>(p, p) += 1e-9;
      cv::Mat delta;
      if (!cv::solve(a, -jtr, delta, cv::DECOMP_CHOLESKY)) break;
      std::vector<double> xn = x;
      for (int p = 0; p < params; ++p) xn[size_t(p)] += delta.at<double>(p);
      std::vector<double> rn;
      if (residuals(xn, rn) && rn.size() == r.size() && sum_of_squares(rn) < cost) {
        const double gain = cost - sum_of_squares(rn);
        x = xn, r = rn, cost = sum_of_squares(rn);
        lambda = std::max(1e-7, lambda * 0.3);
        improved = true;
        if (gain < 1e-9 * (1 + cost)) iter = max_iterations;
        break;
      }
      lambda *= 10;
    }
    if (!improved) break;
  }
}

}  // namespace

LeastSquaresResult minimise_from_starts(const ResidualFunction& residuals,
                                        const std::vector<std::vector<double>>& starts,
                                        const std::vector<double>& steps, int max_iterations) {
  LeastSquaresResult best;
  double best_cost = 1e300;
  for (const std::vector<double>& start : starts) {
    if (start.size() != steps.size()) continue;
    std::vector<double> x = start, r;
    if (!residuals(x, r)) continue;
    double cost = sum_of_squares(r);
    minimise(residuals, steps, max_iterations, x, r, cost);
    if (cost < best_cost) best_cost = cost, best.x = x, best.ok = true;
  }
  best.cost = best_cost;
  return best;
}

}  // namespace camruler::solid
