// `camruler calibrate`: calibrates one camera from chessboard photos or a video and reports the
// RMS reprojection error, every view's error, image coverage and the views worth dropping.
#include "command.h"
#include "exit_codes.h"
#include "stereo_common.h"
#include "stereo_input.h"

#include "camruler/io/stereo_calibration_io.h"
#include "camruler/stereo/board_calibration.h"

#include <nlohmann/json.hpp>

#include <iostream>

namespace camruler::app {
namespace {

struct Options {
  std::vector<std::string> inputs;
  std::string board = "9x6";
  double square_mm = 25;
  std::string output;
  int every = 0;
  bool json = false;
};

RunFn setup_calibrate(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("inputs", o->inputs, "chessboard photos (files, globs, folders) or one video")
      ->required();
  sub.add_option("--board", o->board, "inner corners per row x per column, e.g. 9x6")
      ->capture_default_str();
  sub.add_option("--square", o->square_mm, "side of one square in mm")->capture_default_str();
  sub.add_option("-o,--output", o->output, "write the calibration (OpenCV YAML) here");
  sub.add_option("--every", o->every, "use every N-th frame of a video (default 15)");
  sub.add_flag("--json", o->json, "print the report as JSON");
  return [o] {
    const auto corners = parse_corners(o->board);
    if (!corners || !(o->square_mm > 0)) {
      std::cerr << "camruler calibrate: --board must look like 9x6 and --square be positive.\n";
      return int(kExitUsage);
    }
    const stereo::BoardSpec board{*corners, o->square_mm};
    std::vector<std::string> names;
    std::vector<std::vector<cv::Point2f>> views;
    cv::Size size;
    int frames = 0;
    for (const std::string& input : o->inputs) {
      std::string error;
      auto source = FrameSource::open(input, error);
      if (!source) {
        std::cerr << "camruler calibrate: " << error << "\n";
        return int(kExitInput);
      }
      const bool video = source->frame_count() < 0;
      const int every = o->every > 0 ? o->every : (video ? 15 : 1);
      for (int index = 0;; ++index) {
        auto frame = source->next(error);
        if (!error.empty()) {
          std::cerr << "camruler calibrate: " << error << "\n";
          return int(kExitInput);
        }
        if (!frame) break;
        if (index % every) continue;
        ++frames;
        if (size.area() == 0) size = frame->size();
        if (frame->size() != size) {
          std::cerr << "camruler calibrate: " << input << " frame " << index + 1 << " is "
                    << frame->cols << "x" << frame->rows << " but the first was " << size.width
                    << "x" << size.height << "; all views need one size.\n";
          return int(kExitInput);
        }
        if (auto found = stereo::find_board_corners(*frame, board)) {
          views.push_back(*found);
          names.push_back(video ? input + "#" + std::to_string(index + 1) : input);
        }
        if (video && index > 100000) break;
      }
    }
    if (views.empty()) {
      std::cerr << "camruler calibrate: the " << o->board
                << " chessboard was not found in any of the " << frames
                << " image(s); check --board (inner corners, not squares).\n";
      return int(kExitNoReference);
    }
    const stereo::CameraCalibrationReport report = stereo::calibrate_camera(views, size, board);
    if (!report.ok) {
      std::cerr << "camruler calibrate: " << report.reason << ".\n";
      return int(kExitNoReference);
    }
    const cv::Matx33d& K = report.calibration.intrinsics.camera_matrix;
    if (o->json) {
      nlohmann::json j;
      j["views_found"] = views.size();
      j["frames"] = frames;
      j["image_size"] = {size.width, size.height};
      j["rms_px"] = report.calibration.rms_px;
      j["fx"] = K(0, 0);
      j["fy"] = K(1, 1);
      j["cx"] = K(0, 2);
      j["cy"] = K(1, 2);
      j["distortion"] = report.calibration.intrinsics.distortion;
      j["coverage"] = report.coverage;
      for (size_t i = 0; i < views.size(); ++i)
        j["views"].push_back({{"view", names[i]}, {"rms_px", report.view_rms_px[i]}});
      j["views_to_drop"] = report.views_to_drop;
      j["warnings"] = report.warnings;
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << "board found in " << views.size() << " of " << frames << " image(s), "
                << size.width << "x" << size.height << "\n";
      std::cout << "RMS reprojection error: " << fixed(report.calibration.rms_px, 3) << " px\n";
      std::cout << "fx " << fixed(K(0, 0), 2) << "  fy " << fixed(K(1, 1), 2) << "  cx "
                << fixed(K(0, 2), 2) << "  cy " << fixed(K(1, 2), 2) << " px\n";
      std::cout << "coverage: " << int(report.coverage * 100) << "% of the image\n";
      for (size_t i = 0; i < views.size(); ++i)
        std::cout << "  view " << i + 1 << " " << names[i] << ": "
                  << fixed(report.view_rms_px[i], 3) << " px\n";
      for (const auto& w : report.warnings) std::cout << "warning: " << w << "\n";
    }
    if (!o->output.empty()) {
      const std::string error = io::write_camera_calibration(o->output, report.calibration);
      if (!error.empty()) {
        std::cerr << "camruler calibrate: " << error << "\n";
        return int(kExitOutput);
      }
    }
    return int(kExitOk);
  };
}

const bool registered = register_command(
    {"calibrate", "Calibrate one camera from chessboard photos or a video", &setup_calibrate});

}  // namespace
}  // namespace camruler::app
