// `camruler locate IMAGE (--plane FILE | --board COLSxROWS --square MM) [--calib FILE]
// [--model FILE] [--json FILE] [--annotate FILE]`: per object on a calibrated work plane, in
// board millimetres, the naive centre, M-Calib's corrected centre, the pose-corrected centre and
// the fitted cuboid (centre, size, height). See docs/WORKPLANE.md.
#include "command.h"
#include "exit_codes.h"

#include "camruler/detect/yolo_detector.h"
#include "camruler/detect/yolo_segmenter.h"
#include "camruler/io/image_loader.h"
#include "camruler/io/locate_annotation.h"
#include "camruler/io/locate_json.h"
#include "camruler/io/plane_calibration_io.h"
#include "camruler/media/image_encoding.h"
#include "camruler/plane/board_calibration.h"
#include "camruler/plane/locate.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace camruler::app {
namespace {

struct LocateArgs {
  std::string image;
  std::string plane_file;
  std::string background;
  std::string board;
  double square_mm = 0;
  std::string calib;
  std::string model;
  std::string seg_model;
  float conf = 0.25f;
  std::string json;
  std::string annotate;
  int k = 0;
  std::string anchor = "half";
  bool no_cuboid = false;
  bool keep_shadows = false;
};

std::string opt(const std::optional<cv::Point2d>& p) {
  if (!p) return "        -        ";
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%7.2f, %7.2f)", p->x, p->y);
  return buf;
}

int run_locate(const LocateArgs& a) {
  const char* me = "camruler locate: ";
  if (a.plane_file.empty() && (a.board.empty() || a.square_mm <= 0)) {
    std::cerr << me
              << "give --plane FILE (from `camruler plane calibrate`) or --board COLSxROWS "
                 "and --square MM to calibrate from this photo.\n";
    return kExitUsage;
  }
  if (a.k < 0 || (a.anchor != "top" && a.anchor != "half")) {
    std::cerr << me << "--k must be 0 (all) or more and --anchor top or half.\n";
    return kExitUsage;
  }
  plane::BoardSpec board;
  if (!a.board.empty()) {
    char x = 0, extra = 0;
    if (std::sscanf(a.board.c_str(), "%d%c%d%c", &board.inner_cols, &x, &board.inner_rows,
                    &extra) != 3 ||
        (x != 'x' && x != 'X') || a.square_mm <= 0 ||
        !(board.square_mm = a.square_mm, board.valid())) {
      std::cerr
          << me
          << "--board must look like 8x6 (inner corners) and --square be a positive size in mm.\n";
      return kExitUsage;
    }
  }
  std::optional<CameraIntrinsics> intrinsics;
  if (!a.calib.empty()) {
    auto read = io::read_camera_intrinsics(a.calib);
    if (const std::string* e = read ? nullptr : &read.error().message) {
      std::cerr << me << *e << ".\n";
      return kExitInput;
    }
    intrinsics = std::get<CameraIntrinsics>(read);
  }
  if (!a.model.empty() && !a.seg_model.empty()) {
    std::cerr << me << "give --model (boxes) or --seg-model (top faces and sides), not both.\n";
    return kExitUsage;
  }
  std::unique_ptr<detect::YoloSegmenter> segmenter;
  std::optional<plane::FaceClasses> face_classes;
  if (!a.seg_model.empty()) {
    detect::YoloOptions yolo;
    yolo.model_path = a.seg_model;
    yolo.conf_threshold = a.conf;
    std::string error;
    segmenter = detect::YoloSegmenter::create(yolo, &error);
    if (segmenter) face_classes = plane::face_classes(segmenter->class_names(), {});
    if (segmenter && !face_classes)
      error = "'" + a.seg_model + "' is not a two-class top-face/sides model (its classes are " +
              "not named top and side, and it has " +
              std::to_string(segmenter->class_names().size()) + ")";
    if (!segmenter || !face_classes) {
      std::cerr << me << error << ".\n";
      return kExitModel;
    }
  }
  std::unique_ptr<detect::YoloDetector> detector;
  if (!a.model.empty()) {
    detect::YoloOptions yolo;
    yolo.model_path = a.model;
    yolo.conf_threshold = a.conf;
    std::string error;
    detector = detect::YoloDetector::create(yolo, &error);
    if (!detector) {
      std::cerr << me << error << ".\n";
      return kExitModel;
    }
  }
  auto loaded = io::load_image(a.image);
  if (auto* e = std::get_if<io::LoadError>(&loaded)) {
    std::cerr << me << e->message << "\n";
    return kExitInput;
  }
  const cv::Mat& bgr = std::get<cv::Mat>(loaded);

  plane::PlaneCalibration cal;
  if (!a.plane_file.empty()) {
    auto read = io::read_plane_calibration(a.plane_file);
    if (const std::string* e = read ? nullptr : &read.error().message) {
      std::cerr << me << *e << ".\n";
      return kExitInput;
    }
    cal = std::get<plane::PlaneCalibration>(read);
    if (!a.board.empty() &&
        (cal.board.inner_cols != board.inner_cols || cal.board.inner_rows != board.inner_rows ||
         std::abs(cal.board.square_mm - board.square_mm) > 1e-6)) {
      std::cerr << me << "--board/--square differ from the board in " << a.plane_file << ".\n";
      return kExitUsage;
    }
    if (cal.image_size != bgr.size()) {
      std::cerr << me << a.plane_file << " was calibrated on " << cal.image_size.width << "x"
                << cal.image_size.height << " images, but " << a.image << " is " << bgr.cols << "x"
                << bgr.rows << "; calibrate again at this size.\n";
      return kExitInput;
    }
  } else {
    plane::BoardCalibrationOptions options;
    options.intrinsics = intrinsics;
    const auto report = plane::calibrate_board(bgr, board, options);
    if (!report.calibration) {
      std::cerr
          << me << report.reason
          << ". Objects on the board hide it: calibrate once on the empty board with `camruler "
             "plane calibrate` and pass --plane.\n";
      return kExitNoReference;
    }
    cal = *report.calibration;
  }

  cv::Mat empty;
  std::string background = a.background;
  // The empty cell's photo kept with the calibration (`plane calibrate --keep-background`), when
  // no other is given and no model finds the objects.
  if (background.empty() && cal.background && a.model.empty() && a.seg_model.empty()) {
    if (const std::string changed = io::verify_background_file(*cal.background); !changed.empty()) {
      std::cerr << me << changed << "; calibrate again or give --background.\n";
      return kExitInput;
    }
    background = cal.background->path;
  }
  if (!background.empty()) {
    if (!a.model.empty() || !a.seg_model.empty()) {
      std::cerr << me
                << "--background finds the objects itself; give it without --model or "
                   "--seg-model.\n";
      return kExitUsage;
    }
    auto loaded_empty = io::load_image(background);
    if (auto* e = std::get_if<io::LoadError>(&loaded_empty)) {
      std::cerr << me << "background photo: " << e->message << "\n";
      return kExitInput;
    }
    empty = std::get<cv::Mat>(loaded_empty);
  }

  plane::LocateOptions options;
  options.k = a.k;
  options.anchor = a.anchor == "top" ? plane::CorrectionAnchor::kTopFace
                                     : plane::CorrectionAnchor::kSilhouetteHalf;
  options.fit_cuboid = !a.no_cuboid;
  options.finding.remove_shadows = !a.keep_shadows;
  std::vector<detect::Detection> detections;
  if (detector) detections = detector->detect(bgr);
  plane::ModelFacesReport faces;
  if (segmenter) faces = plane::pair_faces(segmenter->segment(bgr), *face_classes, {});
  const plane::LocateReport report =
      !empty.empty() ? plane::locate_objects_against_background(cal, bgr, empty, options)
                     : plane::locate_objects(cal, bgr, options, detector ? &detections : nullptr,
                                             segmenter ? &faces.objects : nullptr);
  if (!report.ok()) {
    std::cerr << me << report.reason << ".\n";
    return kExitInput;
  }
  if (!report.note.empty()) std::printf("note: %s\n", report.note.c_str());
  std::printf("%zu object(s) (%s); plane mm, origin %s; pose %s; %.0f ms\n", report.objects.size(),
              report.object_finder.c_str(), plane::origin_corner_name(cal.origin),
              !report.pose_known                  ? "unknown"
              : report.pose_from_given_intrinsics ? "from given intrinsics"
                                                  : "estimated",
              report.timings.total_ms);
  // "corrected" is M-Calib's corrected centre (from the pose and the edges' height when the pose
  // is known); "uniform V_ul" the paper's literal uniform image shift, beside it.
  std::printf("%-3s %-19s %-19s %-19s %-19s %s\n", "id", "naive", "corrected", "uniform V_ul",
              "cuboid", "cuboid L x W x H mm");
  for (const plane::LocatedObject& o : report.objects) {
    char dims[64] = "-";
    if (o.cuboid)
      std::snprintf(dims, sizeof dims, "%.1f x %.1f x %.1f", o.cuboid->length_mm,
                    o.cuboid->width_mm, o.cuboid->height_mm);
    std::printf("%-3d %s %s %s %s %s%s\n", o.id, opt(o.naive_center_mm).c_str(),
                opt(o.corrected_center_mm).c_str(), opt(o.uniform_shift_center_mm).c_str(),
                opt(o.cuboid ? std::optional<cv::Point2d>(o.cuboid->center_in_plane) : std::nullopt)
                    .c_str(),
                dims, o.reliable ? "" : "  (unreliable)");
    for (const std::string& w : o.warnings) std::printf("    note: %s\n", w.c_str());
  }
  if (!a.json.empty()) {
    std::ofstream f(a.json);
    f << io::locate_report_to_json(report, cal, std::filesystem::path(a.image).filename().string())
             .dump(2)
      << "\n";
    if (!f) {
      std::cerr << me << "cannot write " << a.json << ".\n";
      return kExitOutput;
    }
  }
  if (!a.annotate.empty() &&
      !media::write_image(a.annotate, io::annotate_locate(bgr, cal, report))) {
    std::cerr << me << "cannot write " << a.annotate << ".\n";
    return kExitOutput;
  }
  bool all_reliable = true;
  for (const auto& o : report.objects) all_reliable = all_reliable && o.reliable;
  return all_reliable ? kExitOk : kExitPartial;
}

RunFn setup_locate(CLI::App& sub) {
  auto args = std::make_shared<LocateArgs>();
  sub.add_option("image", args->image, "Photo of the work plane with objects on it")->required();
  sub.add_option("--plane", args->plane_file, "Plane calibration from `camruler plane calibrate`");
  sub.add_option("--background", args->background,
                 "Photo of the same cell without the objects (same camera, same place): objects "
                 "are found anywhere on the plane as what differs from it");
  sub.add_option("--board", args->board,
                 "Inner corners COLSxROWS: calibrate from this photo (board must be visible)");
  sub.add_option("--square", args->square_mm, "Square size in mm (with --board)");
  sub.add_option("--calib", args->calib,
                 "Camera intrinsics from `camruler calibrate` (with --board)");
  sub.add_option("--model", args->model,
                 "YOLO ONNX model: find objects with it instead of by board difference");
  sub.add_option("--seg-model", args->seg_model,
                 "YOLOv8-seg ONNX model with two classes (top face, sides): objects and faces "
                 "from its masks");
  sub.add_option("--conf", args->conf, "Detector confidence threshold (default 0.25)");
  sub.add_option("--json", args->json, "Write the report as JSON (schema camruler.locate/1)");
  sub.add_option("--annotate", args->annotate,
                 "Write the photo with faces, E_u, E_l, V_ul and centres drawn");
  sub.add_option(
      "--k", args->k,
      "Algorithm 2's candidate count (default 0: all of E_l; the paper: a neighbourhood)");
  sub.add_option("--anchor", args->anchor,
                 "half (silhouette centre + V_ul/2, default) or top (top face + V_ul)");
  sub.add_flag("--no-cuboid", args->no_cuboid, "Skip the cuboid fit");
  sub.add_flag("--keep-shadows", args->keep_shadows,
               "Count cast shadows on the board as part of the objects (no shadow model)");
  return [args] { return run_locate(*args); };
}

const bool registered = register_command(
    {"locate",
     "Locate objects on a calibrated work plane (M-Calib): centres, cuboid size and height",
     &setup_locate});

}  // namespace
}  // namespace camruler::app
