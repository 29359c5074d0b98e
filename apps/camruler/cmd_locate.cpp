// `camruler locate IMAGE`: per object on a calibrated work plane (--plane, or --board and --square
// to calibrate on this photo), in board millimetres, the naive centre, M-Calib's corrected centre,
// the pose-corrected centre and the fitted cuboid (centre, size, height). The work is
// plane::locate_photo (plane/locate_pipeline.h); this file wires the files and the command line
// (locate_options.h) to it. See docs/WORKPLANE.md.
#include "command.h"
#include "exit_codes.h"
#include "locate_options.h"

#include "camruler/detect/yolo_detector.h"
#include "camruler/detect/yolo_segmenter.h"
#include "camruler/io/image_loader.h"
#include "camruler/io/locate_annotation.h"
#include "camruler/io/locate_json.h"
#include "camruler/io/locate_text.h"
#include "camruler/io/plane_calibration_io.h"
#include "camruler/media/image_encoding.h"
#include "camruler/plane/board_calibration.h"
#include "camruler/plane/locate_pipeline.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace camruler::app {
namespace {

constexpr const char* kMe = "camruler locate: ";

// The models named on the command line, loaded once.
struct Models {
  std::unique_ptr<detect::YoloDetector> detector;
  std::unique_ptr<detect::YoloSegmenter> segmenter;
  plane::FaceClasses face_classes;
};

int fail(int code, const std::string& sentence) {
  std::cerr << kMe << sentence << "\n";
  return code;
}

// Loads --model or --seg-model; an exit code other than kExitOk on failure (said on stderr).
int load_models(const LocateArgs& a, Models& m) {
  detect::YoloOptions yolo;
  yolo.conf_threshold = a.conf;
  std::string error;
  if (!a.seg_model.empty()) {
    yolo.model_path = a.seg_model;
    m.segmenter = detect::YoloSegmenter::create(yolo, &error);
    if (!m.segmenter) return fail(kExitModel, error + ".");
    const auto classes = plane::face_classes(m.segmenter->class_names(), {});
    if (!classes)
      return fail(kExitModel, "'" + a.seg_model +
                                  "' is not a two-class top-face/sides model (its classes are "
                                  "not named top and side, and it has " +
                                  std::to_string(m.segmenter->class_names().size()) + ").");
    m.face_classes = *classes;
  }
  if (!a.model.empty()) {
    yolo.model_path = a.model;
    m.detector = detect::YoloDetector::create(yolo, &error);
    if (!m.detector) return fail(kExitModel, error + ".");
  }
  return kExitOk;
}

// The work plane: read from --plane (checked against --board and the photo's size) or
// calibrated on this photo's board.
int plane_calibration(const LocateArgs& a, const std::optional<plane::BoardSpec>& board,
                      const std::optional<CameraIntrinsics>& intrinsics, const cv::Mat& bgr,
                      plane::PlaneCalibration& cal) {
  if (a.plane_file.empty()) {
    plane::BoardCalibrationOptions options;
    options.intrinsics = intrinsics;
    const auto report = plane::calibrate_board(bgr, *board, options);
    if (!report.calibration)
      return fail(kExitNoReference,
                  report.reason +
                      ". Objects on the board hide it: calibrate once on the empty board with "
                      "`camruler plane calibrate` and pass --plane.");
    cal = *report.calibration;
    return kExitOk;
  }
  auto read = io::read_plane_calibration(a.plane_file);
  if (!read) return fail(exit_code_of(read.status()), read.error().message + ".");
  cal = std::get<plane::PlaneCalibration>(read);
  if (board &&
      (cal.board.inner_cols != board->inner_cols || cal.board.inner_rows != board->inner_rows ||
       std::abs(cal.board.square_mm - board->square_mm) > 1e-6))
    return fail(kExitUsage, "--board/--square differ from the board in " + a.plane_file + ".");
  if (cal.image_size != bgr.size())
    return fail(kExitInput, a.plane_file + " was calibrated on " +
                                std::to_string(cal.image_size.width) + "x" +
                                std::to_string(cal.image_size.height) + " images, but " + a.image +
                                " is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                                "; calibrate again at this size.");
  return kExitOk;
}

// What finds the objects: a model, the empty cell's photo (given, or kept with the
// calibration by `plane calibrate --keep-background`), else the board difference.
int object_source(const LocateArgs& a, const plane::PlaneCalibration& cal, Models& m,
                  plane::ObjectSource& source) {
  const bool model = m.detector || m.segmenter;
  std::string background = a.background;
  if (background.empty() && cal.background && !model) {
    if (const std::string changed = io::verify_background_file(*cal.background); !changed.empty())
      return fail(kExitInput, changed + "; calibrate again or give --background.");
    background = cal.background->path;
  }
  if (!background.empty()) {
    if (model)
      return fail(kExitUsage,
                  "--background finds the objects itself; give it without --model or --seg-model.");
    auto loaded = io::load_image(background);
    if (auto* e = std::get_if<io::LoadError>(&loaded))
      return fail(kExitInput, "background photo: " + e->message);
    source = plane::BackgroundSource{std::get<cv::Mat>(loaded)};
  } else if (m.segmenter) {
    source = plane::SegmentationSource{m.segmenter.get(), m.face_classes, {}};
  } else if (m.detector) {
    source = plane::DetectorSource{m.detector.get(), nullptr};
  }
  return kExitOk;
}

int write_outputs(const LocateArgs& a, const cv::Mat& bgr, const plane::PlaneCalibration& cal,
                  const plane::LocateReport& report) {
  if (!a.json.empty()) {
    std::ofstream f(a.json);
    f << io::locate_report_to_json(report, cal, std::filesystem::path(a.image).filename().string())
             .dump(2)
      << "\n";
    if (!f) return fail(kExitOutput, "cannot write " + a.json + ".");
  }
  if (!a.annotate.empty() && !media::write_image(a.annotate, io::annotate_locate(bgr, cal, report)))
    return fail(kExitOutput, "cannot write " + a.annotate + ".");
  return kExitOk;
}

int run_locate(const LocateArgs& a) {
  if (a.plane_file.empty() && (a.board.empty() || a.square_mm <= 0))
    return fail(kExitUsage,
                "give --plane FILE (from `camruler plane calibrate`) or --board COLSxROWS and "
                "--square MM to calibrate from this photo.");
  plane::LocateOptions options;
  options.k = a.k;
  const auto anchor = plane::parse_correction_anchor(a.anchor);
  if (!anchor || !plane::locate_options_problem(options).empty())
    return fail(kExitUsage, "--k must be 0 (all) or more and --anchor top or half.");
  options.anchor = *anchor;
  options.fit_cuboid = !a.no_cuboid;
  options.finding.remove_shadows = !a.keep_shadows;
  std::optional<plane::BoardSpec> board;
  if (!a.board.empty() && !(board = plane::parse_board_spec(a.board, a.square_mm)))
    return fail(
        kExitUsage,
        "--board must look like 8x6 (inner corners) and --square be a positive size in mm.");
  std::optional<CameraIntrinsics> intrinsics;
  if (!a.calib.empty()) {
    auto read = io::read_camera_intrinsics(a.calib);
    if (!read) return fail(exit_code_of(read.status()), read.error().message + ".");
    intrinsics = std::get<CameraIntrinsics>(read);
  }
  if (!a.model.empty() && !a.seg_model.empty())
    return fail(kExitUsage, "give --model (boxes) or --seg-model (top faces and sides), not both.");
  Models models;
  if (int code = load_models(a, models); code != kExitOk) return code;
  auto loaded = io::load_image(a.image);
  if (auto* e = std::get_if<io::LoadError>(&loaded)) return fail(kExitInput, e->message);
  const cv::Mat& bgr = std::get<cv::Mat>(loaded);
  plane::PlaneCalibration cal;
  if (int code = plane_calibration(a, board, intrinsics, bgr, cal); code != kExitOk) return code;
  plane::ObjectSource source;
  if (int code = object_source(a, cal, models, source); code != kExitOk) return code;

  const plane::LocateReport report = plane::locate_photo(cal, bgr, source, options);
  if (!report.ok()) return fail(kExitInput, report.reason + ".");
  std::cout << io::locate_report_text(report, cal) << std::flush;
  if (int code = write_outputs(a, bgr, cal, report); code != kExitOk) return code;
  for (const auto& o : report.objects)
    if (!o.reliable) return kExitPartial;
  return kExitOk;
}

RunFn setup_locate(CLI::App& sub) {
  auto args = std::make_shared<LocateArgs>();
  add_locate_options(sub, *args);
  return [args] { return run_locate(*args); };
}

const bool registered = register_command(
    {"locate",
     "Locate objects on a calibrated work plane (M-Calib): centres, cuboid size and height",
     &setup_locate});

}  // namespace
}  // namespace camruler::app
