// `camruler measure IMAGE...`: real dimensions of the objects in photos with a reference sheet.
#include "command.h"
#include "exit_codes.h"

#include "camruler/detect/yolo_detector.h"
#include "camruler/io/measure_json.h"
#include "camruler/io/measure_outputs.h"
#include "camruler/io/measure_photo.h"
#include "camruler/measure/box_object.h"
#include "camruler/measure/measure_pipeline.h"
#include "camruler/media/image_encoding.h"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <unistd.h>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

namespace camruler::app {
namespace {

struct MeasureArgs {
  std::vector<std::string> images;
  std::string reference = "a4";
  std::string units = "mm";
  std::string method = "plane";
  std::string json_path, csv_path, annotate_path, svg_path;
  int jobs = 1;
  double min_confidence = 0.60;
  double object_height_mm = 0;
  double focal_px = 0;
  std::string model_path;
  std::string detector = "auto";
  int imgsz = 0;
  bool full_resolution = false;
  std::vector<std::string> boxes;
};

struct Outcome {
  int exit_code = kExitOk;
  std::string error;  // one sentence for stderr
  measure::MeasureReport report;
  cv::Mat image;  // kept only when an annotated image is asked for
};

int exit_code_for(measure::MeasureFailure f) {
  switch (f) {
    case measure::MeasureFailure::kNone:
      return kExitOk;
    case measure::MeasureFailure::kMultipleReferences:
    case measure::MeasureFailure::kAmbiguousReference:
      return kExitAmbiguous;
    case measure::MeasureFailure::kInvalidBox:
      return kExitUsage;
    case measure::MeasureFailure::kInvalidOptions:
      return kExitInput;
    default:
      return kExitNoReference;
  }
}

// With several images, FILE.ext becomes FILE_<image stem>.ext.
std::string per_image_path(const std::string& path, const std::string& image, size_t count) {
  if (path.empty() || count == 1) return path;
  const std::filesystem::path p(path);
  const std::string stem = std::filesystem::path(image).stem().string();
  return (p.parent_path() / (p.stem().string() + "_" + stem + p.extension().string())).string();
}

bool write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  return bool(out);
}

// "box h=59.2 ", "cylinder_standing d=66.0 h=168.0 ", "other h<=80.0 " ("h=?" when the height
// cannot be measured from the photo).
std::string solid_flags(const measure::SolidMeasurement& solid, bool height_measured,
                        LengthUnit unit, int decimals) {
  const auto number = [&](double mm) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*f", decimals, from_mm(mm, unit));
    return std::string(text);
  };
  std::string flags = std::string(measure::solid_shape_name(solid.shape)) + " ";
  if (solid.diameter_mm > 0) flags += "d=" + number(solid.diameter_mm) + " ";
  if (!height_measured) return flags + "h=? ";
  return flags + (solid.height_upper_bound ? "h<=" : "h=") + number(solid.height_mm) + " ";
}

void print_table(const std::string& name, const measure::MeasureReport& r, LengthUnit unit) {
  const char* u = unit_suffix(unit).data();
  std::printf("%s: %s found (confidence %.2f), %zu object(s), method %s\n", name.c_str(),
              r.reference.name.c_str(), r.sheet ? r.sheet->confidence : 0.0, r.objects.size(),
              measure::method_name(r.method));
  if (r.objects.empty()) return;
  std::printf("  %3s  %9s %9s %9s %9s %9s %11s %9s  %s\n", "id", "length", "width", "extent_x",
              "extent_y", "diagonal", "area", "+-", "flags");
  const int d = unit == LengthUnit::kMillimetre ? 1 : 3;
  for (const auto& o : r.objects) {
    const auto& m = o.metrics;
    std::string flags;
    if (o.label != "object") flags += o.label + " ";
    if (o.has_height) flags += o.height_corrected ? "height-corrected " : "has-height ";
    if (o.overhangs_sheet) flags += "overhangs ";
    if (o.touches_image_border) flags += "cut-off ";
    if (o.solid) flags += solid_flags(*o.solid, o.height_measured, unit, d);
    std::printf("  %3d  %9.*f %9.*f %9.*f %9.*f %9.*f %11.*f %9.*f  %s\n", o.id, d,
                from_mm(m.length_mm, unit), d, from_mm(m.width_mm, unit), d,
                from_mm(m.extent_x_mm, unit), d, from_mm(m.extent_y_mm, unit), d,
                from_mm(m.diagonal_mm, unit), d, area_from_mm2(m.area_mm2, unit), d,
                from_mm(o.uncertainty_mm, unit), flags.c_str());
  }
  std::printf("  (lengths in %s, area in %s^2)\n", u, u);
  for (const auto& note : r.notes) std::printf("  note: %s\n", note.c_str());
}

RunFn setup_measure(CLI::App& sub) {
  auto args = std::make_shared<MeasureArgs>();
  sub.add_option("images", args->images, "Photos (JPEG, PNG, ...) with the reference in view")
      ->required();
  sub.add_option(
      "--reference,-r", args->reference,
      "a4 (default), a3, a5, letter, legal, card, WxH in mm, or disc:DIAMETER_MM[@POSITION] "
      "(POSITION: left, right, top, bottom, top-left, ..., largest, smallest or X,Y)");
  sub.add_option("--units,-u", args->units, "mm (default), cm or in");
  sub.add_option("--method", args->method,
                 "plane (perspective-correct, default) or bbox (the A4 paper's)");
  sub.add_option("--json", args->json_path, "Write results as JSON (schema camruler.measure/1)");
  sub.add_option("--csv", args->csv_path, "Write one CSV row per object");
  sub.add_option("--annotate", args->annotate_path, "Write the photo with outlines and dimensions");
  sub.add_option("--svg", args->svg_path, "Write object outlines at true scale (mm)");
  sub.add_option("--jobs,-j", args->jobs, "Images measured in parallel (default 1)");
  sub.add_option("--min-confidence", args->min_confidence,
                 "Reference confidence gate, 0..1 (default 0.60)");
  sub.add_option("--object-height", args->object_height_mm,
                 "Height of the objects in mm: corrects their footprint for perspective");
  sub.add_option(
      "--model", args->model_path,
      "YOLOv8/YOLO11 detect ONNX export: labels objects and finds those beside the sheet");
  sub.add_option("--detector", args->detector, "auto (yolo when --model is given), yolo or none");
  sub.add_option("--imgsz", args->imgsz,
                 "Detector input size, a multiple of 32 (default: the model's)");
  sub.add_option("--box", args->boxes,
                 "X,Y,W,H: pixel box around an object on the sheet's plane, on or beside the "
                 "sheet (e.g. a foot on the floor); repeatable")
      ->take_all();
  sub.add_flag("--full-resolution", args->full_resolution,
               "Decode photos over 8 megapixels at full size (slower; default: half size)");
  sub.add_option("--focal-px", args->focal_px,
                 "Focal length in pixels (for --object-height; default: from the photo's EXIF "
                 "35 mm-equivalent focal length, else from the sheet)");
  return [args]() -> int {
    std::string error;
    auto ref = parse_reference_spec(args->reference, &error);
    if (!ref) {
      std::cerr << "camruler measure: " << error << ".\n";
      return kExitUsage;
    }
    auto unit = parse_length_unit(args->units);
    if (!unit) {
      std::cerr << "camruler measure: unknown unit '" << args->units << "': use mm, cm or in.\n";
      return kExitUsage;
    }
    if (args->method != "plane" && args->method != "bbox") {
      std::cerr << "camruler measure: unknown method '" << args->method
                << "': use plane or bbox.\n";
      return kExitUsage;
    }
    if (args->jobs < 1 || args->jobs > 256) {
      std::cerr << "camruler measure: --jobs must be between 1 and 256.\n";
      return kExitUsage;
    }
    io::MeasurePhotoOptions photo;
    photo.full_resolution = args->full_resolution;
    photo.keep_image = !args->annotate_path.empty();
    measure::MeasureOptions& options = photo.measure;
    options.reference = *ref;
    options.method =
        args->method == "bbox" ? measure::MeasureMethod::kBbox : measure::MeasureMethod::kPlane;
    options.min_confidence = args->min_confidence;
    if (args->object_height_mm != 0) options.object_height_mm = args->object_height_mm;
    if (args->focal_px != 0) options.focal_px = args->focal_px;
    for (const std::string& text : args->boxes) {
      auto box = measure::parse_pixel_box(text);
      if (!box) {
        std::cerr << "camruler measure: --box '" << text
                  << "' is not a box: give X,Y,W,H in pixels, e.g. --box 1200,2400,900,1400.\n";
        return kExitUsage;
      }
      options.object_boxes_in_image.push_back(*box);
    }
    if (std::string invalid = options.validate(); !invalid.empty()) {
      std::cerr << "camruler measure: " << invalid << ".\n";
      return kExitUsage;
    }

    const bool use_model =
        args->detector == "yolo" || (args->detector == "auto" && !args->model_path.empty());
    if (args->detector != "auto" && args->detector != "yolo" && args->detector != "none") {
      std::cerr << "camruler measure: unknown detector '" << args->detector
                << "': use yolo or none.\n";
      return kExitUsage;
    }
    if (use_model && args->model_path.empty()) {
      std::cerr
          << "camruler measure: --detector yolo needs --model FILE (a YOLO detect ONNX export).\n";
      return kExitUsage;
    }
    // One detector per worker: a network is not safe to share between threads.
    std::vector<std::unique_ptr<detect::YoloDetector>> detectors;
    if (use_model) {
      detect::YoloOptions yolo;
      yolo.model_path = args->model_path;
      yolo.input_size = args->imgsz;
      for (const auto& name : options.reference_class_names)
        yolo.class_conf[name] = float(args->min_confidence);
      for (int t = 0; t < std::max(1, std::min<int>(args->jobs, int(args->images.size()))); ++t) {
        std::string error;
        auto d = detect::YoloDetector::create(yolo, &error);
        if (!d) {
          std::cerr << "camruler measure: " << error << ".\n";
          return kExitModel;
        }
        detectors.push_back(std::move(d));
      }
    }
    const size_t n = args->images.size();
    std::vector<Outcome> outcomes(n);
    std::atomic<size_t> next{0}, done{0};
    std::mutex progress_mutex;
    const bool show_progress = n > 1 && isatty(STDERR_FILENO);
    const int jobs = int(std::min<size_t>(args->jobs, n));
    if (jobs > 1) cv::setNumThreads(1);  // parallel over images instead of inside each
    auto worker = [&](int slot) {
      io::MeasurePhotoOptions local = photo;
      if (!detectors.empty()) local.measure.detector = detectors[slot].get();
      for (size_t i; (i = next++) < n;) {
        Outcome& out = outcomes[i];
        auto measured = io::measure_photo_file(args->images[i], local);
        if (auto* e = std::get_if<io::LoadError>(&measured)) {
          out.exit_code = kExitInput;
          out.error = e->message;
        } else {
          io::PhotoMeasurement& m = std::get<io::PhotoMeasurement>(measured);
          out.report = std::move(m.report);
          out.exit_code = exit_code_for(out.report.failure);
          if (!out.report.ok()) out.error = args->images[i] + ": " + out.report.message;
          // Outlines are in the photo's pixels: draw on an image of that size.
          if (m.reduction != 1 && !m.image.empty())
            cv::resize(m.image, out.image, m.original_size, 0, 0, cv::INTER_LINEAR);
          else
            out.image = std::move(m.image);
        }
        const size_t d = ++done;
        if (show_progress) {
          std::lock_guard lock(progress_mutex);
          const int width = 30, filled = int(width * d / n);
          std::fprintf(stderr, "\r[%s%s] %zu/%zu", std::string(filled, '#').c_str(),
                       std::string(width - filled, ' ').c_str(), d, n);
          if (d == n) std::fprintf(stderr, "\n");
        }
      }
    };
    std::vector<std::thread> threads;
    for (int t = 1; t < jobs; ++t) threads.emplace_back(worker, t);
    worker(0);
    for (auto& t : threads) t.join();

    int failures = 0, last_code = kExitOk;
    bool output_failed = false;
    nlohmann::json all = nlohmann::json::array();
    std::string csv = io::measure_csv_header();
    for (size_t i = 0; i < n; ++i) {
      const Outcome& out = outcomes[i];
      const std::string& name = args->images[i];
      if (out.exit_code != kExitOk) {
        ++failures;
        last_code = out.exit_code;
        std::cerr << "camruler measure: " << out.error << ".\n";
        if (out.report.image_size.area() == 0) {
          all.push_back({{"schema", io::kMeasureSchema},
                         {"image", {{"name", name}}},
                         {"error", {{"code", "unreadable_input"}, {"message", out.error}}}});
          continue;
        }
      } else {
        print_table(name, out.report, *unit);
        csv += io::measure_csv_rows(out.report, *unit, name);
      }
      all.push_back(io::measure_report_to_json(out.report, *unit, name));
      if (out.exit_code == kExitOk) {
        const std::string svg = per_image_path(args->svg_path, name, n);
        if (!svg.empty() && !write_text(svg, io::measure_svg(out.report))) output_failed = true;
        const std::string ann = per_image_path(args->annotate_path, name, n);
        if (!ann.empty()) {
          try {
            if (!media::write_image(ann, io::annotate_measurements(out.image, out.report, *unit)))
              output_failed = true;
          } catch (const cv::Exception&) {
            output_failed = true;
          }
        }
      }
    }
    if (!args->json_path.empty()) {
      const nlohmann::json doc =
          n == 1 ? all[0] : nlohmann::json{{"schema", io::kMeasureSchema}, {"results", all}};
      if (!write_text(args->json_path, doc.dump(2) + "\n")) output_failed = true;
    }
    if (!args->csv_path.empty() && !write_text(args->csv_path, csv)) output_failed = true;
    if (output_failed) {
      std::cerr << "camruler measure: could not write an output file; check that its folder exists "
                   "and is writable.\n";
      return kExitOutput;
    }
    if (failures == 0) return kExitOk;
    if (n == 1) return last_code;
    std::cerr << "camruler measure: " << failures << " of " << n << " images failed.\n";
    return failures == int(n) ? last_code : kExitPartial;
  };
}

const bool registered = register_command(
    {"measure", "Measure objects in photos with a reference sheet (A4, Letter, card, WxH)",
     &setup_measure});

}  // namespace
}  // namespace camruler::app
