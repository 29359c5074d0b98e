// `camruler measure IMAGE...`: real dimensions of the objects in photos with a reference sheet.
#include "command.h"
#include "exit_codes.h"

#include "camruler/detect/yolo_detector.h"
#include "camruler/io/measure_batch.h"
#include "camruler/io/measure_json.h"
#include "camruler/io/measure_outputs.h"
#include "camruler/io/measure_request.h"
#include "camruler/io/measure_table.h"
#include "camruler/measure/measure_failure_status.h"
#include "camruler/measure/measure_pipeline.h"
#include "camruler/media/image_encoding.h"

#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>

namespace camruler::app {
namespace {

struct MeasureArgs {
  std::vector<std::string> images;
  io::MeasureRequestText request;
  std::string json_path, csv_path, annotate_path, svg_path;
  int jobs = 1;
};

int exit_code_for(measure::MeasureFailure f) {
  return exit_code_of(measure::failure_status(f));
}

int exit_code_for(const io::PhotoOutcome& o) {
  return o.load_error ? exit_code_of(o.load_error->status) : exit_code_for(o.report.failure);
}

bool write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  return bool(out);
}

// The SVG and annotated photo of one measured photo; false when a file could not be written.
bool write_photo_outputs(const MeasureArgs& args, const std::string& name,
                         const io::PhotoOutcome& out, LengthUnit unit) {
  const size_t n = args.images.size();
  bool ok = true;
  const std::string svg = io::output_path_for_image(args.svg_path, name, n);
  if (!svg.empty() && !write_text(svg, io::measure_svg(out.report))) ok = false;
  const std::string ann = io::output_path_for_image(args.annotate_path, name, n);
  if (ann.empty()) return ok;
  try {
    return media::write_image(ann, io::annotate_measurements(out.image, out.report, unit)) && ok;
  } catch (const cv::Exception&) {
    return false;
  }
}

// A progress bar on stderr when it is a terminal and there are several photos.
std::function<void(size_t, size_t)> progress_bar(size_t photos) {
  if (photos < 2 || !isatty(STDERR_FILENO)) return {};
  return [](size_t done, size_t n) {
    const int width = 30, filled = int(width * done / n);
    std::fprintf(stderr, "\r[%s%s] %zu/%zu", std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), done, n);
    if (done == n) std::fprintf(stderr, "\n");
  };
}

// Tables on stdout, errors on stderr, then the files; the process's exit status.
int report_outcomes(const MeasureArgs& args, const std::vector<io::PhotoOutcome>& outcomes,
                    LengthUnit unit) {
  const size_t n = outcomes.size();
  int failures = 0, last_code = kExitOk;
  bool output_failed = false;
  nlohmann::json all = nlohmann::json::array();
  std::string csv = io::measure_csv_header();
  for (size_t i = 0; i < n; ++i) {
    const io::PhotoOutcome& out = outcomes[i];
    const std::string& name = args.images[i];
    if (!out.ok()) {
      ++failures;
      last_code = exit_code_for(out);
      std::cerr << "camruler measure: " << out.error(name) << ".\n";
      if (out.report.image_size.area() == 0) {
        all.push_back(io::measure_unreadable_json(name, out.error(name)));
        continue;
      }
    } else {
      std::fputs(io::measure_table_text(name, out.report, unit).c_str(), stdout);
      csv += io::measure_csv_rows(out.report, unit, name);
    }
    all.push_back(io::measure_report_to_json(out.report, unit, name));
    if (out.ok() && !write_photo_outputs(args, name, out, unit)) output_failed = true;
  }
  if (!args.json_path.empty() &&
      !write_text(args.json_path, io::measure_batch_json(all).dump(2) + "\n"))
    output_failed = true;
  if (!args.csv_path.empty() && !write_text(args.csv_path, csv)) output_failed = true;
  if (output_failed) {
    std::cerr << "camruler measure: could not write an output file; check that its folder exists "
                 "and is writable.\n";
    return kExitOutput;
  }
  if (failures == 0) return kExitOk;
  if (n == 1) return last_code;
  std::cerr << "camruler measure: " << failures << " of " << n << " images failed.\n";
  return failures == int(n) ? last_code : kExitPartial;
}

RunFn setup_measure(CLI::App& sub) {
  auto args = std::make_shared<MeasureArgs>();
  sub.add_option("images", args->images, "Photos (JPEG, PNG, ...) with the reference in view")
      ->required();
  sub.add_option(
      "--reference,-r", args->request.reference,
      "a4 (default), a3, a5, letter, legal, card, WxH in mm, or disc:DIAMETER_MM[@POSITION] "
      "(POSITION: left, right, top, bottom, top-left, ..., largest, smallest or X,Y)");
  sub.add_option("--units,-u", args->request.units, "mm (default), cm or in");
  sub.add_option("--method", args->request.method,
                 "plane (perspective-correct, default) or bbox (the A4 paper's)");
  sub.add_option("--json", args->json_path, "Write results as JSON (schema camruler.measure/1)");
  sub.add_option("--csv", args->csv_path, "Write one CSV row per object");
  sub.add_option("--annotate", args->annotate_path, "Write the photo with outlines and dimensions");
  sub.add_option("--svg", args->svg_path, "Write object outlines at true scale (mm)");
  sub.add_option("--jobs,-j", args->jobs, "Images measured in parallel (default 1)");
  sub.add_option("--min-confidence", args->request.min_confidence,
                 "Reference confidence gate, 0..1 (default 0.60)");
  sub.add_option("--object-height", args->request.object_height_mm,
                 "Height of the objects in mm: corrects their footprint for perspective");
  sub.add_option(
      "--model", args->request.model_path,
      "YOLOv8/YOLO11 detect ONNX export: labels objects and finds those beside the sheet");
  sub.add_option("--detector", args->request.detector,
                 "auto (yolo when --model is given), yolo or none");
  sub.add_option("--imgsz", args->request.imgsz,
                 "Detector input size, a multiple of 32 (default: the model's)");
  sub.add_option("--box", args->request.boxes,
                 "X,Y,W,H: pixel box around an object on the sheet's plane, on or beside the "
                 "sheet (e.g. a foot on the floor); repeatable")
      ->take_all();
  sub.add_flag("--full-resolution", args->request.full_resolution,
               "Decode photos over 8 megapixels at full size (slower; default: half size)");
  sub.add_option("--focal-px", args->request.focal_px,
                 "Focal length in pixels (for --object-height; default: from the photo's EXIF "
                 "35 mm-equivalent focal length, else from the sheet)");
  return [args]() -> int {
    args->request.keep_image = !args->annotate_path.empty();
    auto parsed = io::parse_measure_request(args->request);
    if (auto* error = std::get_if<std::string>(&parsed)) {
      std::cerr << "camruler measure: " << *error << ".\n";
      return kExitUsage;
    }
    const io::MeasureRequest& request = std::get<io::MeasureRequest>(parsed);
    if (args->jobs < 1 || args->jobs > 256) {
      std::cerr << "camruler measure: --jobs must be between 1 and 256.\n";
      return kExitUsage;
    }
    io::MeasureBatchOptions batch;
    batch.photo = request.photo;
    batch.jobs = args->jobs;
    batch.progress = progress_bar(args->images.size());
    std::vector<std::unique_ptr<detect::YoloDetector>> detectors;
    if (request.detector) {
      std::string error;
      detectors = io::batch_detectors(*request.detector, args->jobs, args->images.size(), &error);
      if (detectors.empty()) {
        std::cerr << "camruler measure: " << error << ".\n";
        return kExitModel;
      }
      for (const auto& d : detectors) batch.detectors.push_back(d.get());
    }
    return report_outcomes(*args, io::measure_photos(args->images, batch), request.unit);
  };
}

const bool registered = register_command(
    {"measure", "Measure objects in photos with a reference sheet (A4, Letter, card, WxH)",
     &setup_measure});

}  // namespace
}  // namespace camruler::app
