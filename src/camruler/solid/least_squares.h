// Levenberg-Marquardt with a numeric (central-difference) Jacobian, from several starts; the
// lowest cost wins. Small problems only (a handful of parameters, a few hundred residuals), as
// the solid fits are: the normal equations are solved densely.
//
//   auto residuals = [&](const std::vector<double>& x, std::vector<double>& r) { ...; return true;
//   }; LeastSquaresResult fit = minimise_from_starts(residuals, {{0, 0}}, {1e-3, 1e-3}, 60);
#pragma once

#include <functional>
#include <vector>

namespace camruler::solid {

// Fills `r` (same length for every x) and returns true, or false where x is not admissible (the
// step is refused).
using ResidualFunction = std::function<bool(const std::vector<double>& x, std::vector<double>& r)>;

struct LeastSquaresResult {
  bool ok = false;  // some start was admissible
  std::vector<double> x;
  double cost = 0;  // sum of squared residuals at x
};

double sum_of_squares(const std::vector<double>& r);

// `steps`: the finite-difference step of each parameter (its size is the parameter count).
LeastSquaresResult minimise_from_starts(const ResidualFunction& residuals,
                                        const std::vector<std::vector<double>>& starts,
                                        const std::vector<double>& steps, int max_iterations);

}  // namespace camruler::solid
