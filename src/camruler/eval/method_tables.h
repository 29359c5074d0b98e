// The paper-style tables of `camruler eval measure` on the repository's own generated scenes:
// flat objects lying wholly on the sheet, each matched to the nearest reported centre (within a
// third of its width), their length and width errors per object type, lighting condition and
// camera tilt, for the plane and bbox methods side by side; sheets found per lighting.
//
//   MethodTables tables;
//   for (...) verbose_lines += tables.add(plane_report, bbox_report, truth);
//   std::fputs(tables.text(scenes).c_str(), stdout);
#pragma once

#include "camruler/measure/measure_pipeline.h"
#include "camruler/synth/scene.h"

#include <map>
#include <string>
#include <utility>

namespace camruler::eval {

// Absolute and percent errors.
struct ErrorStat {
  double abs_sum = 0, pct_sum = 0;
  int n = 0;
  void add(double measured, double truth);
  double mae() const;   // NaN when empty
  double mape() const;  // percent, NaN when empty
};

class MethodTables {
 public:
  // One scene measured with both methods. Returns a line per matched object and method
  // (what --verbose prints).
  std::string add(const measure::MeasureReport& plane, const measure::MeasureReport& bbox,
                  const synth::SceneTruth& truth);
  std::string text(int scenes) const;

 private:
  std::map<std::string, ErrorStat> by_kind_[2];  // method -> kind -> errors
  std::map<std::string, ErrorStat> by_lighting_[2];
  std::map<std::string, std::pair<int, int>> sheet_found_;  // lighting -> found, total
  ErrorStat tilt_low_[2], tilt_high_[2];  // flat objects: tilt <= 10, 10 < tilt <= 50
  int objects_ = 0, objects_found_ = 0;
};

}  // namespace camruler::eval
