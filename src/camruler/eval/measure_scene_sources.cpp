#include "camruler/eval/measure_scene_sources.h"

namespace camruler::eval {

TrueScene true_scene_from_synth(const synth::SceneTruth& truth, const std::string& name) {
  TrueScene scene;
  scene.name = name;
  if (!truth.sheet_corners_in_image.empty())
    scene.sheet_corners_px = truth.sheet_corners_in_image.front();
  scene.texture = truth.table.empty() ? "unknown" : truth.table;
  scene.lighting = truth.lighting.empty() ? "unknown" : truth.lighting;
  scene.tilt_deg = truth.tilt_deg;
  for (const synth::ObjectTruth& o : truth.objects) {
    TrueObject t;
    t.shape = o.kind;
    t.silhouette_px = o.silhouette_in_image;
    t.length_mm = o.metrics.length_mm;
    t.width_mm = o.metrics.width_mm;
    t.height_mm = o.height_mm;
    t.truncated = !o.fully_visible;
    scene.objects.push_back(std::move(t));
  }
  return scene;
}

ReportedScene reported_scene_from_measure(const measure::MeasureReport& report) {
  ReportedScene scene;
  scene.sheet_found = report.ok() && report.sheet.has_value();
  scene.message = report.message;
  if (report.sheet) scene.confidence = report.sheet->confidence;
  if (!scene.sheet_found) return scene;
  scene.sheet_corners_px = report.sheet->corners_in_image;
  for (const measure::ObjectMeasurement& o : report.objects) {
    ReportedObject r{o.center_in_image, o.metrics.length_mm, o.metrics.width_mm, {}, ""};
    if (o.solid) {
      r.shape = measure::solid_shape_name(o.solid->shape);
      if (o.height_measured && !o.solid->height_upper_bound) r.height_mm = o.solid->height_mm;
    }
    scene.objects.push_back(std::move(r));
  }
  return scene;
}

}  // namespace camruler::eval
