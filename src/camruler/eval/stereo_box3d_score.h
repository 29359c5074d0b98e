// Scoring a fitted upright 3D box (stereo/upright_box_fit.h) against an object's true
// dimensions. The fit names its sides by what the camera sees (width across the line of sight,
// depth along it); the truth names them by the object (length along its own x axis). Each fitted
// side is compared with the true side it lies along: the fitted width with the true length when
// the width axis is within 45 degrees of the object's length axis, else with the true width.
// A side the camera did not see (the depth of a box seen face-on) is not scored.
#pragma once

#include "camruler/stereo/upright_box_fit.h"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace camruler::eval {

struct Box3dTruth {
  double length_mm = 0, width_mm = 0, height_mm = 0;
  cv::Vec3d length_axis;  // unit, the object's x axis in the left camera frame
};

// Accuracy percentages (stereo::accuracy_percent) of each true side; nullopt: not observed.
struct Box3dAccuracy {
  double width = 0, height = 0;
  std::optional<double> length;
};

Box3dAccuracy score_box3d(const stereo::FittedBox3d& fitted, const Box3dTruth& truth);

// "  <label>  N boxes  width x%  height y%  length z% (on K with the length side seen)".
std::string box3d_summary_line(const std::string& label, const std::vector<Box3dAccuracy>& rows);

}  // namespace camruler::eval
