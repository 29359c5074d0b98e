#include "camruler/io/measure_request.h"

#include "camruler/core/reference_spec.h"
#include "camruler/measure/box_object.h"

namespace camruler::io {

std::variant<MeasureRequest, std::string> parse_measure_request(const MeasureRequestText& text) {
  std::string error;
  auto reference = parse_reference_spec(text.reference, &error);
  if (!reference) return error;
  auto unit = parse_length_unit(text.units);
  if (!unit) return "unknown unit '" + text.units + "': use mm, cm or in";
  if (text.method != "plane" && text.method != "bbox")
    return "unknown method '" + text.method + "': use plane or bbox";
  MeasureRequest request;
  request.unit = *unit;
  request.photo.full_resolution = text.full_resolution;
  request.photo.keep_image = text.keep_image;
  measure::MeasureOptions& options = request.photo.measure;
  options.reference = *reference;
  options.method =
      text.method == "bbox" ? measure::MeasureMethod::kBbox : measure::MeasureMethod::kPlane;
  options.min_confidence = text.min_confidence;
  if (text.object_height_mm != 0) options.object_height_mm = text.object_height_mm;
  if (text.focal_px != 0) options.focal_px = text.focal_px;
  for (const std::string& box_text : text.boxes) {
    auto box = measure::parse_pixel_box(box_text);
    if (!box)
      return "--box '" + box_text +
             "' is not a box: give X,Y,W,H in pixels, e.g. --box 1200,2400,900,1400";
    options.object_boxes_in_image.push_back(*box);
  }
  if (std::string invalid = options.validate(); !invalid.empty()) return invalid;
  if (text.detector != "auto" && text.detector != "yolo" && text.detector != "none")
    return "unknown detector '" + text.detector + "': use yolo or none";
  const bool use_model =
      text.detector == "yolo" || (text.detector == "auto" && !text.model_path.empty());
  if (!use_model) return request;
  if (text.model_path.empty())
    return "--detector yolo needs --model FILE (a YOLO detect ONNX export)";
  detect::YoloOptions& yolo = request.detector.emplace();
  yolo.model_path = text.model_path;
  yolo.input_size = text.imgsz;
  for (const auto& name : options.reference_class_names)
    yolo.class_conf[name] = float(text.min_confidence);
  return request;
}

}  // namespace camruler::io
