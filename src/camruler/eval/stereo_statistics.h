// Mean and median of the accuracy lists of the stereo evaluations (NaN when empty, printed as
// "nan"), and a fixed-decimals number for their tables.
#pragma once

#include "camruler/eval/text_format.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace camruler::eval {

inline double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / double(v.size());
}

inline double median_of(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline std::string fixed_decimals(double value, int decimals) {
  return formatted("%.*f", decimals, value);
}

}  // namespace camruler::eval
