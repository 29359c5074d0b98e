#include "camruler/server/locate_service.h"

#include "camruler/detect/detector.h"
#include "camruler/io/image_loader.h"
#include "camruler/io/locate_json.h"
#include "camruler/io/plane_calibration_io.h"
#include "camruler/plane/locate_pipeline.h"
#include "camruler/server/http_status.h"
#include "camruler/server/upload_checks.h"

#include <memory>
#include <mutex>

namespace camruler::server {
namespace {

ApiReply bad_field(const std::string& field, const std::string& why) {
  return api_error(400, "bad_field", "The field '" + field + "' " + why);
}

// The empty cell's photo kept with the calibration, loaded once; a sentence when it cannot be.
std::string load_kept_background(LocateServiceOptions& o) {
  if (!o.background.empty() || !o.calibration.background) return "";
  if (std::string changed = io::verify_background_file(*o.calibration.background); !changed.empty())
    return changed;
  auto loaded = io::load_image(o.calibration.background->path);
  if (auto* e = std::get_if<io::LoadError>(&loaded)) return e->message;
  o.background = std::get<cv::Mat>(loaded);
  return "";
}

}  // namespace

UploadHandler make_locate_handler(LocateServiceOptions options) {
  const std::string background_error = load_kept_background(options);
  auto shared = std::make_shared<LocateServiceOptions>(std::move(options));
  auto detector_mutex = std::make_shared<std::mutex>();
  return [shared, detector_mutex, background_error](const Upload& upload) -> ApiReply {
    const LocateServiceOptions& o = *shared;
    plane::LocateOptions locate;
    std::string detector_choice = "auto", finder = "auto";
    for (const auto& [key, value] : upload.fields) {
      if (key == "k") {
        int k = -1;  // 0 is valid: every point of E_l (the default)
        try {
          size_t used = 0;
          k = std::stoi(value, &used);
          if (used != value.size()) k = -1;
        } catch (const std::exception&) {
          k = -1;
        }
        locate.k = k;
        if (!plane::locate_options_problem(locate).empty())
          return bad_field(key, "must be a whole number from 0 (all of E_l) to " +
                                    std::to_string(plane::kMaxCandidateCount) + ".");
      } else if (key == "anchor") {
        const auto anchor = plane::parse_correction_anchor(value);
        if (!anchor) return bad_field(key, "must be top or half.");
        locate.anchor = *anchor;
      } else if (key == "cuboid") {
        if (value != "true" && value != "false") return bad_field(key, "must be true or false.");
        locate.fit_cuboid = value == "true";
      } else if (key == "detector") {
        if (value != "auto" && value != "none" && value != "model")
          return bad_field(key, "must be auto, none or model.");
        detector_choice = value;
      } else if (key == "finder") {
        if (value != "auto" && value != "board" && value != "background")
          return bad_field(key, "must be auto, board or background.");
        finder = value;
      } else {
        return api_error(
            400, "bad_field",
            "Unknown field '" + key +
                "'; accepted: image, background, k, anchor, cuboid, detector, finder.");
      }
    }
    if (detector_choice == "model" && !o.detector)
      return api_error(400, "no_model",
                       "No detection model is loaded; start the server with --model FILE or use "
                       "detector=none.");
    const bool use_detector = o.detector && detector_choice != "none";

    io::LoadOptions load;
    load.max_megapixels = o.max_megapixels;
    auto decoded = io::decode_image(std::vector<uint8_t>(upload.bytes.begin(), upload.bytes.end()),
                                    upload.name, load);
    if (auto* error = std::get_if<io::LoadError>(&decoded)) {
      return api_error(http_status(error->status), upload_error_code(error->status),
                       error->message);
    }
    const cv::Mat& bgr = std::get<cv::Mat>(decoded);
    const cv::Size expected = o.calibration.image_size;
    if (bgr.size() != expected)
      return api_error(422, "size_mismatch",
                       "The work plane was calibrated on " + std::to_string(expected.width) + "x" +
                           std::to_string(expected.height) + " photos, but this one is " +
                           std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                           "; use the calibrated camera at the same resolution.");
    cv::Mat background = o.background;
    if (!upload.background.empty()) {
      auto decoded_background =
          io::decode_image(std::vector<uint8_t>(upload.background.begin(), upload.background.end()),
                           "background", load);
      if (auto* error = std::get_if<io::LoadError>(&decoded_background))
        return api_error(http_status(error->status), upload_error_code(error->status),
                         "Background photo: " + error->message);
      background = std::get<cv::Mat>(decoded_background);
    }
    if (finder == "background" && background.empty())
      return api_error(400, "no_background",
                       background_error.empty()
                           ? "No background photo: send the empty cell's photo as the file field "
                             "'background', or calibrate with --keep-background."
                           : "The background photo kept with the calibration is unusable: " +
                                 background_error + ".");
    const bool against_background = finder != "board" && !background.empty();
    plane::ObjectSource source;
    if (against_background)
      source = plane::BackgroundSource{background};
    else if (use_detector)
      source = plane::DetectorSource{o.detector, detector_mutex.get()};
    const plane::LocateReport report = plane::locate_photo(o.calibration, bgr, source, locate);
    if (!report.ok()) {
      ApiReply reply = api_error(422, "locate_failed", report.reason);
      if (!against_background)
        reply.body["error"]["hint"] =
            "Take the photo with the calibrated camera in the same place, the board in view and "
            "the objects on it.";
      return reply;
    }
    return {200, io::locate_report_to_json(report, o.calibration, upload.name)};
  };
}

}  // namespace camruler::server
