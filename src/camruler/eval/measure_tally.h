// Sums of scene scores (measure_score.h): sheets found and wrong, flat and 3D objects matched and
// their mean absolute error, split objects and spurious reports; overall and per table texture,
// lighting and camera-tilt band.
//
//   GroupedTally tally;
//   for (...) tally.add(truth, score_scene(truth, reported));
//   std::printf("%.2f mm\n", tally.all.flat_mae());
#pragma once

#include "camruler/eval/measure_scene.h"
#include "camruler/eval/measure_score.h"

#include <map>
#include <string>

namespace camruler::eval {

struct MeasureTally {
  int scenes = 0, sheets_found = 0, wrong_sheets = 0;
  int flat_objects = 0, flat_matched = 0;    // scored objects at most 2 mm tall
  int solid_objects = 0, solid_matched = 0;  // scored objects taller than that
  double flat_error_sum_mm = 0, solid_error_sum_mm = 0;
  int split = 0;     // scored objects matched by more than one report
  int spurious = 0;  // reports matching no true object

  void add(const SceneScore& score);
  double flat_mae_mm() const;   // NaN when nothing was matched
  double solid_mae_mm() const;  // footprint error of 3D objects
};

// Length, width and height errors of the 3D objects of one true shape.
struct SolidShapeTally {
  int objects = 0, matched = 0;
  int heights = 0;      // matched objects whose report gave a height
  int shape_right = 0;  // matched objects reported with their true shape
  double length_error_sum_mm = 0, width_error_sum_mm = 0, height_error_sum_mm = 0;
  void add(const std::string& true_shape, const ObjectScore& score);
  double length_mae_mm() const;  // NaN when nothing was matched
  double width_mae_mm() const;
  double height_mae_mm() const;  // NaN when no height was reported
};

// "0-10", "10-30", "30-50" or "50+" degrees (a band holds its upper bound).
// A lighting name may carry extras after '+' ("dim+coloured+glare"): scenes are grouped by the
// base condition and, separately, by each extra.
std::string tilt_band(double tilt_deg);

struct GroupedTally {
  MeasureTally all;
  std::map<std::string, MeasureTally> by_texture, by_lighting, by_light_extra, by_tilt;
  std::map<std::string, SolidShapeTally> solid_by_shape;  // scored objects taller than 2 mm
  void add(const TrueScene& truth, const SceneScore& score);
};

}  // namespace camruler::eval
