#include "camruler/eval/stereo_box3d_score.h"

#include "camruler/eval/stereo_statistics.h"
#include "camruler/stereo/distance_model.h"

#include <cmath>

namespace camruler::eval {

Box3dAccuracy score_box3d(const stereo::FittedBox3d& fitted, const Box3dTruth& truth) {
  const bool width_along_length =
      std::abs(fitted.width_axis.dot(truth.length_axis)) >= std::cos(CV_PI / 4);
  Box3dAccuracy a;
  a.height = stereo::accuracy_percent(fitted.height_mm, truth.height_mm);
  const double seen = stereo::accuracy_percent(
      fitted.width_mm, width_along_length ? truth.length_mm : truth.width_mm);
  const std::optional<double> unseen =
      fitted.depth_observed
          ? std::optional<double>(stereo::accuracy_percent(
                fitted.depth_mm, width_along_length ? truth.width_mm : truth.length_mm))
          : std::nullopt;
  if (width_along_length) {
    a.length = seen;
    // A box seen along its length with its width unseen: the width is not scored either way.
    a.width = unseen.value_or(std::nan(""));
  } else {
    a.width = seen;
    a.length = unseen;
  }
  return a;
}

std::string box3d_summary_line(const std::string& label, const std::vector<Box3dAccuracy>& rows) {
  std::vector<double> width, height, length;
  for (const Box3dAccuracy& a : rows) {
    if (std::isfinite(a.width)) width.push_back(a.width);
    height.push_back(a.height);
    if (a.length) length.push_back(*a.length);
  }
  return formatted(
      "%-12s %3zu boxes  width %s%% (%zu)  height %s%%  length %s%% (%zu with that "
      "side seen)\n",
      label.c_str(), rows.size(), fixed_decimals(mean_of(width), 2).c_str(), width.size(),
      fixed_decimals(mean_of(height), 2).c_str(), fixed_decimals(mean_of(length), 2).c_str(),
      length.size());
}

}  // namespace camruler::eval
