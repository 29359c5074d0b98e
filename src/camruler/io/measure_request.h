// The options of one measurement as a user writes them (reference "disc:24.75@right", units "cm",
// method "bbox", boxes "X,Y,W,H"), checked once and turned into MeasurePhotoOptions and the unit
// of the outputs. An error is one sentence in the command line's words.
//
//   MeasureRequestText text;
//   text.reference = "letter";
//   auto request = parse_measure_request(text);
//   if (auto* error = std::get_if<std::string>(&request)) refuse(*error);
#pragma once

#include "camruler/core/units.h"
#include "camruler/detect/yolo_detector.h"
#include "camruler/io/measure_photo.h"

#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace camruler::io {

struct MeasureRequestText {
  std::string reference = "a4";
  std::string units = "mm";
  std::string method = "plane";  // plane or bbox
  double min_confidence = 0.60;
  double object_height_mm = 0;  // 0: not given
  double focal_px = 0;          // 0: not given
  std::vector<std::string> boxes;
  bool full_resolution = false;
  bool keep_image = false;
  std::string detector = "auto";  // auto (yolo when a model is given), yolo or none
  std::string model_path;         // a YOLO detect ONNX export
  int imgsz = 0;                  // the detector's input size; 0: the model's
};

struct MeasureRequest {
  MeasurePhotoOptions photo;
  LengthUnit unit = LengthUnit::kMillimetre;
  std::optional<detect::YoloOptions> detector;  // when a model labels objects
};

std::variant<MeasureRequest, std::string> parse_measure_request(const MeasureRequestText& text);

}  // namespace camruler::io
