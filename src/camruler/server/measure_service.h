// POST /api/measure: the form fields of docs/WEB_API.md turned into MeasureOptions, the photo
// measured by io::measure_photo (the same decode as the CLI's), and its report serialised exactly
// as `camruler measure --json` does (schema camruler.measure/1), plus a hint when no reference was
// found.
//
//   ServerHandlers handlers{.measure = make_measure_handler({.detector = yolo.get()})};
#pragma once

#include "camruler/core/units.h"
#include "camruler/measure/measure_pipeline.h"
#include "camruler/server/web_server.h"

#include <map>
#include <string>
#include <variant>

namespace camruler::detect {
class Detector;
}

namespace camruler::server {

struct MeasureServiceOptions {
  // Optional model (not owned, outlives the server). Calls into it are serialised, so a detector
  // that is not thread-safe (OpenCV's DNN) may be shared by all workers.
  detect::Detector* detector = nullptr;
  double max_megapixels = 100.0;  // decoded size limit; beyond it: 413
};

struct MeasureRequest {
  measure::MeasureOptions options;
  LengthUnit unit = LengthUnit::kMillimetre;
  bool use_detector = false;
  bool full_resolution = false;  // decode a photo over 8 megapixels at full size
};

// Fields: reference (a4, letter, card, WxH, disc:D), units (mm, cm, in), method (plane, bbox),
// detector (auto, none, model), object_height_mm, min_confidence, full_resolution (0 or 1). Unknown
// or bad fields give a 400 reply naming the field.
std::variant<MeasureRequest, ApiReply> parse_measure_fields(
    const std::map<std::string, std::string>& fields, bool have_detector);

// What to change when a measurement failed, for the page and API users ("" when it did not).
std::string measure_failure_hint(measure::MeasureFailure failure);

UploadHandler make_measure_handler(MeasureServiceOptions options);

}  // namespace camruler::server
