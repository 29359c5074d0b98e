#include "camruler/io/measure_json.h"

#include <cmath>

namespace camruler::io {
namespace {

using nlohmann::json;

double round_to(double v, double step) {
  return std::round(v / step) * step;
}

json point(const cv::Point2d& p, double scale = 1.0, double step = 0.01) {
  return json::array({round_to(p.x / scale, step), round_to(p.y / scale, step)});
}

json matrix(const cv::Matx33d& m) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(json::array({m(r, 0), m(r, 1), m(r, 2)}));
  return rows;
}

const char* failure_code(measure::MeasureFailure f) {
  switch (f) {
    case measure::MeasureFailure::kNone:
      return "ok";
    case measure::MeasureFailure::kNoReference:
      return "no_reference";
    case measure::MeasureFailure::kLowConfidence:
      return "low_confidence";
    case measure::MeasureFailure::kMultipleReferences:
      return "multiple_references";
    case measure::MeasureFailure::kPartialReference:
      return "partial_reference";
    case measure::MeasureFailure::kInvalidOptions:
      return "invalid_input";
    case measure::MeasureFailure::kAmbiguousReference:
      return "ambiguous_reference";
    case measure::MeasureFailure::kInvalidBox:
      return "invalid_box";
  }
  return "error";
}

// The 3D measurement of an object with height (docs/CLI.md, "solid").
json solid_to_json(const measure::SolidMeasurement& solid, bool height_measured, double u,
                   double step) {
  json footprint = json::array();
  for (const auto& p : solid.footprint_in_sheet) footprint.push_back(point(p, u, step));
  json j = {{"shape", measure::solid_shape_name(solid.shape)},
            {"length", round_to(solid.length_mm / u, step)},
            {"width", round_to(solid.width_mm / u, step)},
            {"height", height_measured ? json(round_to(solid.height_mm / u, step)) : json(nullptr)},
            {"height_measured", height_measured},
            {"height_upper_bound", solid.height_upper_bound},
            {"fit_rms_px", round_to(solid.rms_px, 0.01)}};
  if (solid.diameter_mm > 0) j["diameter"] = round_to(solid.diameter_mm / u, step);
  if (solid.shape != measure::SolidShape::kOther) {
    j["yaw_deg"] = round_to(solid.yaw_deg, 0.01);
    j["center_sheet"] = point(solid.center_in_sheet, u, step);
    j["footprint_sheet"] = footprint;
  }
  return j;
}

}  // namespace

nlohmann::json measure_report_to_json(const measure::MeasureReport& report, LengthUnit unit,
                                      const std::string& image_name) {
  const double u = mm_per_unit(unit);
  const double step = unit == LengthUnit::kMillimetre ? 0.01 : 0.0001;
  json j;
  j["schema"] = kMeasureSchema;
  j["image"] = {{"name", image_name},
                {"width", report.image_size.width},
                {"height", report.image_size.height}};
  if (report.image_truncated) j["image"]["truncated"] = true;
  j["units"] = std::string(unit_suffix(unit));
  j["method"] = measure::method_name(report.method);
  json ref = {{"type", report.reference.name},
              {"shape", report.reference.is_disc() ? "disc" : "rectangle"},
              {"short_mm", report.reference.short_mm},
              {"long_mm", report.reference.long_mm}};
  if (report.sheet) {
    const auto& s = *report.sheet;
    json corners = json::array();
    for (const auto& c : s.corners_in_image) corners.push_back(point(c, 1.0, 0.001));
    ref["corners_px"] = corners;
    ref["confidence"] = round_to(s.confidence, 0.001);
    ref["edge_rms_px"] = round_to(s.edge_rms_px, 0.001);
    ref["sheet_from_image"] = matrix(s.sheet_from_image.matrix());
    ref["image_from_sheet"] = matrix(s.sheet_from_image.inverse().matrix());
    ref["perspective_corrected"] = !s.is_disc && report.method == measure::MeasureMethod::kPlane;
    if (s.focal_px) ref["focal_px"] = round_to(*s.focal_px, 0.1);
    ref["mm_per_px_at_center"] = round_to(report.mm_per_px_at_center, 1e-5);
  }
  if (report.discs_found.size() > 1) {
    json discs = json::array();
    for (const auto& [centre, diameter] : report.discs_found)
      discs.push_back({{"center_px", point(centre)}, {"diameter_px", round_to(diameter, 0.01)}});
    ref["discs_found"] = discs;
  }
  j["reference"] = ref;
  json objects = json::array();
  for (const auto& o : report.objects) {
    const auto& m = o.metrics;
    json contour = json::array(), outline = json::array();
    for (const auto& p : o.contour_in_image) contour.push_back(point(p, 1.0, 0.1));
    for (const auto& p : o.outline_in_sheet) outline.push_back(point(p, u, step));
    objects.push_back({{"id", o.id},
                       {"label", o.label},
                       {"length", round_to(m.length_mm / u, step)},
                       {"width", round_to(m.width_mm / u, step)},
                       {"angle_deg", round_to(m.angle_deg, 0.01)},
                       {"extent_x", round_to(m.extent_x_mm / u, step)},
                       {"extent_y", round_to(m.extent_y_mm / u, step)},
                       {"diagonal", round_to(m.diagonal_mm / u, step)},
                       {"area", round_to(m.area_mm2 / (u * u), step)},
                       {"max_feret", round_to(m.max_feret_mm / u, step)},
                       {"uncertainty", round_to(o.uncertainty_mm / u, step)},
                       {"center_px", point(o.center_in_image)},
                       {"center_sheet", point(o.center_in_sheet, u, step)},
                       {"bbox_px", json::array({round_to(o.bbox_in_image.x, 0.01),
                                                round_to(o.bbox_in_image.y, 0.01),
                                                round_to(o.bbox_in_image.width, 0.01),
                                                round_to(o.bbox_in_image.height, 0.01)})},
                       {"contour_px", contour},
                       {"outline_sheet", outline},
                       {"overhangs_sheet", o.overhangs_sheet},
                       {"has_height", o.has_height},
                       {"height_corrected", o.height_corrected},
                       {"touches_image_border", o.touches_image_border},
                       {"score", round_to(o.score, 0.001)},
                       {"source", measure::object_source_name(o.source)}});
    if (o.source == measure::ObjectSource::kBox) objects.back()["box"] = o.box_index;
    if (o.solid) objects.back()["solid"] = solid_to_json(*o.solid, o.height_measured, u, step);
  }
  j["objects"] = objects;
  j["notes"] = report.notes;
  if (!report.ok())
    j["error"] = {{"code", failure_code(report.failure)}, {"message", report.message}};
  return j;
}

nlohmann::json measure_unreadable_json(const std::string& image_name, const std::string& message) {
  return {{"schema", kMeasureSchema},
          {"image", {{"name", image_name}}},
          {"error", {{"code", "unreadable_input"}, {"message", message}}}};
}

nlohmann::json measure_batch_json(const nlohmann::json& results) {
  if (results.size() == 1) return results[0];
  return {{"schema", kMeasureSchema}, {"results", results}};
}

}  // namespace camruler::io
