#include "camruler/eval/measure_tally.h"

#include <cmath>

namespace camruler::eval {

void MeasureTally::add(const SceneScore& score) {
  ++scenes;
  sheets_found += score.sheet_found;
  wrong_sheets += score.wrong_sheet;
  spurious += score.spurious;
  for (const ObjectScore& o : score.objects) {
    if (!o.scored) continue;
    const bool matched = o.reports > 0;
    split += o.reports > 1;
    if (o.flat) {
      ++flat_objects;
      flat_matched += matched;
      if (matched) flat_error_sum_mm += o.error_mm;
    } else {
      ++solid_objects;
      solid_matched += matched;
      if (matched) solid_error_sum_mm += o.error_mm;
    }
  }
}

double MeasureTally::flat_mae_mm() const {
  return flat_matched ? flat_error_sum_mm / flat_matched : std::nan("");
}

double MeasureTally::solid_mae_mm() const {
  return solid_matched ? solid_error_sum_mm / solid_matched : std::nan("");
}

void SolidShapeTally::add(const std::string& true_shape, const ObjectScore& o) {
  ++objects;
  if (o.reports == 0) return;
  ++matched;
  shape_right += o.reported_shape == true_shape;
  length_error_sum_mm += o.length_error_mm;
  width_error_sum_mm += o.width_error_mm;
  if (o.height_error_mm) ++heights, height_error_sum_mm += *o.height_error_mm;
}

double SolidShapeTally::length_mae_mm() const {
  return matched ? length_error_sum_mm / matched : std::nan("");
}

double SolidShapeTally::width_mae_mm() const {
  return matched ? width_error_sum_mm / matched : std::nan("");
}

double SolidShapeTally::height_mae_mm() const {
  return heights ? height_error_sum_mm / heights : std::nan("");
}

std::string tilt_band(double tilt_deg) {
  if (tilt_deg <= 10) return "0-10";
  if (tilt_deg <= 30) return "10-30";
  if (tilt_deg <= 50) return "30-50";
  return "50+";
}

void GroupedTally::add(const TrueScene& truth, const SceneScore& score) {
  all.add(score);
  by_texture[truth.texture].add(score);
  const size_t plus = truth.lighting.find('+');
  by_lighting[truth.lighting.substr(0, plus)].add(score);
  for (size_t at = plus; at != std::string::npos;) {
    const size_t next = truth.lighting.find('+', at + 1);
    by_light_extra[truth.lighting.substr(at + 1, next - at - 1)].add(score);
    at = next;
  }
  by_tilt[tilt_band(truth.tilt_deg)].add(score);
  for (size_t i = 0; i < score.objects.size() && i < truth.objects.size(); ++i) {
    const ObjectScore& o = score.objects[i];
    if (o.scored && !o.flat) solid_by_shape[truth.objects[i].shape].add(truth.objects[i].shape, o);
  }
}

}  // namespace camruler::eval
