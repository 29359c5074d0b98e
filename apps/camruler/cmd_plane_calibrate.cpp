// `camruler plane calibrate IMAGE --board COLSxROWS --square MM [-o plane.yaml]`: calibrates a
// work plane from one photo of a checkerboard lying on it (inner corners, as in `camruler
// calibrate`), once for a fixed camera; `camruler locate --plane plane.yaml` then uses it.
// See docs/WORKPLANE.md.
#include "command.h"
#include "exit_codes.h"

#include "camruler/io/image_loader.h"
#include "camruler/io/locate_json.h"
#include "camruler/io/plane_calibration_io.h"
#include "camruler/media/image_encoding.h"
#include "camruler/plane/board_calibration.h"

#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

namespace camruler::app {
namespace {

struct PlaneCalibrateArgs {
  std::string image;
  std::string board;
  double square_mm = 0;
  std::string calib;
  std::string origin = "tl";
  bool ccw = false;
  std::string finder = "sb";
  std::string out;
  std::string json;
  std::string annotate;
  bool keep_background = false;
  bool no_fallback = false;
  bool exhaustive = false;
};

int run_plane_calibrate(const PlaneCalibrateArgs& a) {
  const char* me = "camruler plane calibrate: ";
  plane::BoardSpec board;
  char x = 0, extra = 0;
  if (std::sscanf(a.board.c_str(), "%d%c%d%c", &board.inner_cols, &x, &board.inner_rows, &extra) !=
          3 ||
      (x != 'x' && x != 'X') || a.square_mm <= 0 ||
      !(board.square_mm = a.square_mm, board.valid())) {
    std::cerr << me
              << "--board must look like 8x6 (inner corners, at least 2x2) and --square be a "
                 "positive size in mm.\n";
    return kExitUsage;
  }
  if (a.keep_background && a.out.empty()) {
    std::cerr << me
              << "--keep-background names the photo inside the calibration file: give -o too.\n";
    return kExitUsage;
  }
  plane::BoardCalibrationOptions options;
  const auto origin = plane::parse_origin_corner(a.origin);
  const auto finder = plane::parse_board_finder(a.finder);
  if (!origin || !finder) {
    std::cerr << me << "--origin must be tl, tr, br or bl and --finder sb, classic or hough.\n";
    return kExitUsage;
  }
  options.origin = *origin;
  options.finder = *finder;
  options.x_clockwise = !a.ccw;
  options.fall_back = !a.no_fallback;
  options.exhaustive_search = a.exhaustive;
  if (!a.calib.empty()) {
    auto intrinsics = io::read_camera_intrinsics(a.calib);
    if (const std::string* e = intrinsics ? nullptr : &intrinsics.error().message) {
      std::cerr << me << *e << ".\n";
      return kExitInput;
    }
    options.intrinsics = std::get<CameraIntrinsics>(intrinsics);
  }
  auto loaded = io::load_image(a.image);
  if (auto* e = std::get_if<io::LoadError>(&loaded)) {
    std::cerr << me << e->message << "\n";
    return kExitInput;
  }
  const cv::Mat& bgr = std::get<cv::Mat>(loaded);
  plane::BoardCalibrationReport report = plane::calibrate_board(bgr, board, options);
  if (!report.calibration) {
    std::cerr << me << report.reason << "."
              << (a.exhaustive || a.no_fallback || report.reason.find("no checkerboard") != 0
                      ? ""
                      : " --exhaustive also tries OpenCV's classic finder at full resolution "
                        "(can take minutes on a large photo).")
              << "\n";
    return report.reason.find("image size") != std::string::npos ? kExitInput : kExitNoReference;
  }
  plane::PlaneCalibration& c = *report.calibration;
  if (a.keep_background) {
    auto background = io::describe_background_file(a.image, bgr.size());
    if (auto* e = std::get_if<std::string>(&background)) {
      std::cerr << me << *e << ".\n";
      return kExitInput;
    }
    c.background = std::get<plane::BackgroundReference>(background);
  }
  const plane::BoardSearchAttempt& last = report.attempts.back();
  std::printf("board %dx%d inner corners, %.2f mm squares, found by %s at %d px in %.0f ms%s\n",
              board.inner_cols, board.inner_rows, board.square_mm, c.finder.c_str(),
              last.searched_side_px, report.seconds * 1000,
              report.attempts.size() > 1 ? " (after the finders before it failed)" : "");
  std::printf("plane frame: origin %s at (%.1f, %.1f) px, x %s; board %.0f x %.0f mm\n",
              plane::origin_corner_name(c.origin), c.origin_in_image.x, c.origin_in_image.y,
              c.x_clockwise ? "clockwise" : "counter-clockwise", c.board_size_mm.width,
              c.board_size_mm.height);
  std::printf("homography fit: %.3f mm RMS; paper's ratio r = %.4f mm/px\n", c.rms_mm, c.mm_per_px);
  if (c.pose)
    std::printf("camera: tilt %.1f deg, f %.1f px (%s)\n", c.pose->tilt_deg,
                c.pose->intrinsics.camera_matrix(0, 0),
                c.pose->from_given_intrinsics ? "given intrinsics" : "estimated from the board");
  else
    std::printf("camera: pose unknown (seen nearly straight down; give --calib for the pose)\n");
  if (!a.out.empty()) {
    if (const std::string error = io::write_plane_calibration(a.out, c); !error.empty()) {
      std::cerr << me << error << ".\n";
      return kExitOutput;
    }
    std::printf("wrote %s%s\n", a.out.c_str(),
                c.background ? " (with this photo as the empty cell's background)" : "");
  }
  if (!a.json.empty()) {
    std::ofstream f(a.json);
    f << io::plane_calibration_to_json(c).dump(2) << "\n";
    if (!f) {
      std::cerr << me << "cannot write " << a.json << ".\n";
      return kExitOutput;
    }
  }
  if (!a.annotate.empty()) {
    cv::Mat out = bgr.clone();
    for (size_t k = 0; k < c.corners_in_image.size(); ++k)
      cv::circle(out, c.corners_in_image[k], 4,
                 k == 0 ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 255, 0), 2);
    const cv::Matx33d image_from_plane = c.plane_from_image.inv();
    auto img = [&](double px, double py) {
      const cv::Vec3d v = image_from_plane * cv::Vec3d(px, py, 1);
      return cv::Point(int(v[0] / v[2]), int(v[1] / v[2]));
    };
    cv::arrowedLine(out, img(0, 0), img(3 * board.square_mm, 0), {0, 0, 255}, 3);
    cv::arrowedLine(out, img(0, 0), img(0, 3 * board.square_mm), {0, 200, 0}, 3);
    if (!media::write_image(a.annotate, out)) {
      std::cerr << me << "cannot write " << a.annotate << ".\n";
      return kExitOutput;
    }
  }
  return kExitOk;
}

RunFn setup_plane_calibrate(CLI::App& sub) {
  auto args = std::make_shared<PlaneCalibrateArgs>();
  sub.add_option("image", args->image, "Photo of the checkerboard lying on the work plane")
      ->required();
  sub.add_option("--board", args->board, "Inner corners COLSxROWS, e.g. 8x6 for 9x7 squares")
      ->required();
  sub.add_option("--square", args->square_mm, "Square size in mm")->required();
  sub.add_option("--calib", args->calib,
                 "Camera intrinsics from `camruler calibrate` (gives the pose)");
  sub.add_option("--origin", args->origin,
                 "Board corner used as origin, as seen: tl (default), tr, br, bl");
  sub.add_flag("--ccw", args->ccw,
               "x axis counter-clockwise on screen from the origin (default clockwise)");
  sub.add_option("--finder", args->finder,
                 "Finder tried first: sb (OpenCV, default), classic (OpenCV + cornerSubPix) or "
                 "hough (the paper's); the others follow where it fails");
  sub.add_flag("--no-fallback", args->no_fallback,
               "Only the --finder, on the reduced copy: no other finder, no full resolution");
  sub.add_flag("--exhaustive", args->exhaustive,
               "Where the other finders fail, also OpenCV's classic finder at full resolution "
               "(finds every board a plain OpenCV call finds; can take minutes on a large photo)");
  sub.add_option("-o,--out", args->out, "Write the calibration here (YAML, or XML by extension)");
  sub.add_option("--json", args->json, "Write the calibration summary as JSON");
  sub.add_option("--annotate", args->annotate, "Write the photo with corners and axes drawn");
  sub.add_flag("--keep-background", args->keep_background,
               "The photo shows the empty cell: name it in the calibration (-o) so that "
               "`locate --plane` compares later photos with it");
  return [args] { return run_plane_calibrate(*args); };
}

const bool registered = register_command(
    {"plane calibrate", "Calibrate a work plane from one photo of a checkerboard on it",
     &setup_plane_calibrate});

}  // namespace
}  // namespace camruler::app
