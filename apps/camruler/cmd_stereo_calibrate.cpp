// `camruler stereo calibrate`: calibrates a stereo pair from chessboard image pairs (two image
// sequences, OpenCV's stereo image list, two videos or one side-by-side stream), reports the RMS
// error of each camera and of the pair, per-pair errors and warnings, and writes M1 D1 M2 D2 R T
// E F R1 R2 P1 P2 Q with the image size (OpenCV FileStorage YAML).
#include "command.h"
#include "exit_codes.h"
#include "stereo_common.h"
#include "stereo_input.h"

#include "camruler/io/stereo_calibration_io.h"
#include "camruler/io/stereo_image_list.h"
#include "camruler/stereo/board_calibration.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <iostream>

namespace camruler::app {
namespace {

struct Options {
  std::string left, right, list, sbs;
  std::string board = "9x6";
  double square_mm = 25;
  std::string output;
  int every = 0;
  double alpha = 0;
  bool json = false;
};

RunFn setup_stereo_calibrate(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--left", o->left, "left images (glob, folder) or video");
  sub.add_option("--right", o->right, "right images (glob, folder) or video");
  sub.add_option("--list", o->list, "OpenCV stereo image list (stereo_calib.xml)");
  sub.add_option("--sbs", o->sbs, "one side-by-side stereo video or image sequence");
  sub.add_option("--board", o->board, "inner corners per row x per column, e.g. 9x6")
      ->capture_default_str();
  sub.add_option("--square", o->square_mm, "side of one square in mm (sets the units of T)")
      ->capture_default_str();
  sub.add_option("-o,--output", o->output, "write the rig (OpenCV YAML) here");
  sub.add_option("--every", o->every, "use every N-th frame of a video (default 15)");
  sub.add_option("--alpha", o->alpha, "rectification scaling: 0 valid pixels only, 1 all pixels")
      ->capture_default_str();
  sub.add_flag("--json", o->json, "print the report as JSON");
  return [o] {
    const char* me = "camruler stereo calibrate: ";
    const auto corners = parse_corners(o->board);
    if (!corners || !(o->square_mm > 0)) {
      std::cerr << me << "--board must look like 9x6 and --square be positive.\n";
      return int(kExitUsage);
    }
    const int given = !o->list.empty() + !o->sbs.empty() + (!o->left.empty() || !o->right.empty());
    if (given != 1 || (!o->left.empty() && o->right.empty()) ||
        (o->left.empty() && !o->right.empty())) {
      std::cerr << me << "give --left and --right, or --list, or --sbs.\n";
      return int(kExitUsage);
    }
    const stereo::BoardSpec board{*corners, o->square_mm};
    std::string error;
    std::vector<std::unique_ptr<StereoSource>> sources;
    if (!o->list.empty()) {
      auto list = io::read_stereo_image_list(o->list);
      if (auto* e = std::get_if<std::string>(&list)) {
        std::cerr << me << *e << "\n";
        return int(kExitInput);
      }
      const auto& pairs = std::get<io::StereoImageList>(list);
      for (size_t i = 0; i < pairs.left.size(); ++i) {
        auto s = StereoSource::open_pair(pairs.left[i], pairs.right[i], error);
        if (!s) {
          std::cerr << me << error << "\n";
          return int(kExitInput);
        }
        sources.push_back(std::move(s));
      }
    } else {
      auto s = o->sbs.empty() ? StereoSource::open_pair(o->left, o->right, error)
                              : StereoSource::open_side_by_side(o->sbs, error);
      if (!s) {
        std::cerr << me << error << "\n";
        return int(kExitInput);
      }
      sources.push_back(std::move(s));
    }
    const bool video = o->list.empty() && expand_images(o->sbs.empty() ? o->left : o->sbs).empty();
    const int every = o->every > 0 ? o->every : (video ? 15 : 1);
    std::vector<std::vector<cv::Point2f>> left_views, right_views;
    std::vector<int> pair_numbers;
    cv::Size size;
    int pairs = 0, left_only = 0, right_only = 0;
    for (auto& source : sources) {
      for (int index = 0;; ++index) {
        auto pair = source->next(error);
        if (!error.empty()) {
          std::cerr << me << error << "\n";
          return int(kExitInput);
        }
        if (!pair) break;
        if (index % every) continue;
        ++pairs;
        if (size.area() == 0) size = pair->left.size();
        if (pair->left.size() != size) {
          std::cerr << me << "pair " << pairs << " is " << pair->left.cols << "x" << pair->left.rows
                    << " but the first was " << size.width << "x" << size.height << ".\n";
          return int(kExitInput);
        }
        auto l = stereo::find_board_corners(pair->left, board);
        auto r = stereo::find_board_corners(pair->right, board);
        left_only += l && !r;
        right_only += r && !l;
        if (l && r) {
          left_views.push_back(*l);
          right_views.push_back(*r);
          pair_numbers.push_back(pairs);
        }
      }
    }
    if (left_views.empty()) {
      std::cerr << me << "the " << o->board << " chessboard was not found in both images of any of "
                << pairs << " pair(s); check --board (inner corners, not squares).\n";
      return int(kExitNoReference);
    }
    const stereo::StereoCalibrationReport report =
        stereo::calibrate_stereo(left_views, right_views, size, board, [&] {
          stereo::CalibrationOptions c;
          c.rectify_alpha = o->alpha;
          return c;
        }());
    if (!report.ok) {
      std::cerr << me << report.reason << ".\n";
      return int(kExitNoReference);
    }
    const stereo::StereoCalibration& c = report.calibration;
    std::vector<std::string> warnings = report.warnings;
    if (left_only + right_only > 0)
      warnings.push_back("the board was found in only one image of " +
                         std::to_string(left_only + right_only) + " pair(s); they were skipped");
    if (o->json) {
      nlohmann::json j;
      j["pairs"] = pairs;
      j["pairs_used"] = left_views.size();
      j["image_size"] = {size.width, size.height};
      j["rms_left_px"] = c.rms_left_px;
      j["rms_right_px"] = c.rms_right_px;
      j["rms_pair_px"] = c.rms_pair_px;
      j["baseline_mm"] = c.baseline();
      j["focal_left_px"] = c.left_camera_matrix.at<double>(0, 0);
      j["focal_right_px"] = c.right_camera_matrix.at<double>(0, 0);
      j["focal_rectified_px"] = c.focal_px();
      for (size_t i = 0; i < left_views.size(); ++i)
        j["views"].push_back({{"pair", pair_numbers[i]},
                              {"rms_left_px", report.view_rms_left_px[i]},
                              {"rms_right_px", report.view_rms_right_px[i]}});
      j["coverage_left"] = report.left.coverage;
      j["coverage_right"] = report.right.coverage;
      j["views_to_drop"] = report.views_to_drop;
      j["warnings"] = warnings;
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << "board found in both images of " << left_views.size() << " of " << pairs
                << " pair(s), " << size.width << "x" << size.height << "\n";
      std::cout << "RMS reprojection error: left " << fixed(c.rms_left_px, 3) << " px, right "
                << fixed(c.rms_right_px, 3) << " px, pair " << fixed(c.rms_pair_px, 3) << " px\n";
      std::cout << "focal length: left " << fixed(c.left_camera_matrix.at<double>(0, 0), 1)
                << " px, right " << fixed(c.right_camera_matrix.at<double>(0, 0), 1)
                << " px, rectified " << fixed(c.focal_px(), 1) << " px\n";
      std::cout << "baseline: " << fixed(c.baseline(), 2) << " mm ("
                << fixed(c.baseline() / o->square_mm, 3) << " squares)\n";
      std::cout << "coverage: left " << int(report.left.coverage * 100) << "%, right "
                << int(report.right.coverage * 100) << "%\n";
      for (size_t i = 0; i < left_views.size(); ++i)
        std::cout << "  pair " << pair_numbers[i] << ": left "
                  << fixed(report.view_rms_left_px[i], 3) << " px, right "
                  << fixed(report.view_rms_right_px[i], 3) << " px\n";
      for (const auto& w : warnings) std::cout << "warning: " << w << "\n";
    }
    if (!o->output.empty()) {
      const std::string write_error = io::write_stereo_calibration(o->output, c);
      if (!write_error.empty()) {
        std::cerr << me << write_error << "\n";
        return int(kExitOutput);
      }
    }
    return int(kExitOk);
  };
}

const bool registered = register_command(
    {"stereo calibrate", "Calibrate a stereo pair from chessboard image pairs or videos",
     &setup_stereo_calibrate});

}  // namespace
}  // namespace camruler::app
