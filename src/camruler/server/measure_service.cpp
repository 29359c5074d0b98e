#include "camruler/server/measure_service.h"

#include "camruler/core/reference_spec.h"
#include "camruler/detect/serialized_detector.h"
#include "camruler/io/image_loader.h"
#include "camruler/io/measure_json.h"
#include "camruler/io/measure_photo.h"
#include "camruler/measure/box_object.h"
#include "camruler/measure/measure_failure_status.h"
#include "camruler/server/http_status.h"
#include "camruler/server/upload_checks.h"

#include <charconv>
#include <cmath>
#include <memory>
#include <mutex>

namespace camruler::server {
namespace {

std::optional<double> parse_number(const std::string& text) {
  double value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

// error.field names the refused field, so that a client (the web page) can point at its own
// control for it instead of repeating the message.
ApiReply bad_field(const std::string& field, const std::string& why) {
  ApiReply reply = api_error(400, "bad_field", "The field '" + field + "' " + why);
  reply.body["error"]["field"] = field;
  return reply;
}

}  // namespace

std::variant<MeasureRequest, ApiReply> parse_measure_fields(
    const std::map<std::string, std::string>& fields, bool have_detector) {
  MeasureRequest request;
  std::string detector_choice = "auto";
  for (const auto& [key, value] : fields) {
    if (key == "reference") {
      std::string error;
      auto spec = parse_reference_spec(value, &error);
      if (!spec) return bad_field(key, "is not a reference: " + error);
      request.options.reference = *spec;
    } else if (key == "units" || key == "unit") {
      auto unit = parse_length_unit(value);
      if (!unit) return bad_field(key, "must be mm, cm or in.");
      request.unit = *unit;
    } else if (key == "method") {
      if (value == "plane")
        request.options.method = measure::MeasureMethod::kPlane;
      else if (value == "bbox")
        request.options.method = measure::MeasureMethod::kBbox;
      else
        return bad_field(key, "must be plane or bbox.");
    } else if (key == "detector") {
      if (value != "auto" && value != "none" && value != "model")
        return bad_field(key, "must be auto, none or model.");
      detector_choice = value;
    } else if (key == "object_height_mm") {
      if (value.empty()) continue;  // the page's empty box: no height correction
      auto height = parse_number(value);
      if (!height) return bad_field(key, "must be a number (mm).");
      request.options.object_height_mm = *height;
      if (auto invalid = request.options.validate(); !invalid.empty())
        return bad_field(key, "is out of range: " + invalid + ".");
    } else if (key == "min_confidence") {
      auto gate = parse_number(value);
      if (!gate) return bad_field(key, "must be a number between 0 and 1.");
      request.options.min_confidence = *gate;
      if (auto invalid = request.options.validate(); !invalid.empty())
        return bad_field(key, "is out of range: " + invalid + ".");
    } else if (key == "boxes") {
      // "X,Y,W,H;X,Y,W,H" in photo pixels: objects beside the sheet, on its plane.
      for (size_t start = 0; start < value.size();) {
        const size_t end = std::min(value.find(';', start), value.size());
        auto box = measure::parse_pixel_box(std::string_view(value).substr(start, end - start));
        if (!box) return bad_field(key, "must be boxes X,Y,W,H in pixels, separated by ';'.");
        request.options.object_boxes_in_image.push_back(*box);
        start = end + 1;
      }
      if (auto invalid = request.options.validate(); !invalid.empty())
        return bad_field(key, "is out of range: " + invalid + ".");
    } else if (key == "corners") {
      // "X,Y;X,Y;X,Y;X,Y" in photo pixels, numbered as reference.corners_px.
      std::array<cv::Point2d, 4> corners;
      size_t start = 0, n = 0;
      for (; n < 4 && start <= value.size(); ++n) {
        const size_t end = std::min(value.find(';', start), value.size());
        const std::string point = value.substr(start, end - start);
        const size_t comma = point.find(',');
        auto x = parse_number(point.substr(0, comma));
        auto y = comma == std::string::npos ? std::nullopt : parse_number(point.substr(comma + 1));
        if (!x || !y) break;
        corners[n] = {*x, *y};
        start = end + 1;
      }
      if (n != 4 || start <= value.size())
        return bad_field(key, "must be four points X,Y separated by ';' (the sheet's corners).");
      request.options.sheet_corners_in_image = corners;
      if (auto invalid = request.options.validate(); !invalid.empty())
        return bad_field(key, "is out of range: " + invalid + ".");
    } else if (key == "full_resolution") {
      if (value != "0" && value != "1" && value != "true" && value != "false")
        return bad_field(key, "must be 0 or 1.");
      request.full_resolution = value == "1" || value == "true";
    } else {
      ApiReply reply = api_error(400, "bad_field",
                                 "Unknown field '" + key +
                                     "'; accepted: image, reference, units, method, detector, "
                                     "object_height_mm, min_confidence, boxes, corners, "
                                     "full_resolution.");
      reply.body["error"]["field"] = key;
      return reply;
    }
  }
  if (detector_choice == "model" && !have_detector)
    return api_error(400, "no_model",
                     "No detection model is loaded; start the server with --model FILE or use "
                     "detector=none.");
  request.use_detector = have_detector && detector_choice != "none";
  return request;
}

std::string measure_failure_hint(measure::MeasureFailure failure) {
  using measure::MeasureFailure;
  switch (failure) {
    case MeasureFailure::kNone:
      return "";
    case MeasureFailure::kNoReference:
      return "Lay the objects on a plain sheet of the chosen size, on a darker surface, with all "
             "four corners of the sheet in the photo, and check the reference choice.";
    case MeasureFailure::kLowConfidence:
      return "Retake the photo with even light, less tilt and the sheet's edges clearly visible "
             "(no shadow across them).";
    case MeasureFailure::kMultipleReferences:
      return "Keep only one reference sheet or card in the photo.";
    case MeasureFailure::kPartialReference:
      return "Part of the sheet is outside the photo: step back so that all four corners are in "
             "view.";
    case MeasureFailure::kInvalidOptions:
      return "Check the reference, units and method.";
    case MeasureFailure::kInvalidBox:
      return "Draw the box around one object lying on the same floor or table as the sheet, "
             "inside the photo.";
    case MeasureFailure::kAmbiguousReference:
      return "Click the coin that is the reference (or give its position after the diameter, "
             "e.g. disc:24.26@left).";
  }
  return "";
}

UploadHandler make_measure_handler(MeasureServiceOptions options) {
  std::shared_ptr<detect::Detector> shared;
  if (options.detector) shared = std::make_shared<detect::SerializedDetector>(*options.detector);
  return [options, shared](const Upload& upload) -> ApiReply {
    auto parsed = parse_measure_fields(upload.fields, shared != nullptr);
    if (auto* reply = std::get_if<ApiReply>(&parsed)) return *reply;
    MeasureRequest request = std::get<MeasureRequest>(std::move(parsed));
    if (request.use_detector) request.options.detector = shared.get();

    io::MeasurePhotoOptions photo;
    photo.measure = request.options;
    photo.full_resolution = request.full_resolution;
    photo.max_megapixels = options.max_megapixels;
    auto measured = io::measure_photo(
        std::vector<uint8_t>(upload.bytes.begin(), upload.bytes.end()), upload.name, photo);
    if (auto* error = std::get_if<io::LoadError>(&measured))
      return api_error(http_status(error->status), upload_error_code(error->status),
                       error->message);
    const measure::MeasureReport& report = std::get<io::PhotoMeasurement>(measured).report;
    ApiReply reply{200, io::measure_report_to_json(report, request.unit, upload.name)};
    if (!report.ok()) {
      reply.status = http_status(measure::failure_status(report.failure));
      nlohmann::json& error = reply.body["error"];
      if (!error.is_object()) error = {{"code", "measure_failed"}, {"message", report.message}};
      error["status"] = reply.status;
      error["hint"] = measure_failure_hint(report.failure);
    }
    return reply;
  };
}

}  // namespace camruler::server
