// `camruler eval locate`: M-Calib's Table 3 for our methods on generated work-plane scenes.
// Each scene is rendered twice from the same fixed camera: once empty (the board calibration
// photo, as a robot cell is calibrated once) and once with boxes; every box's footprint centre
// is compared with the naive centre (silhouette centre mapped to the plane), the paper's
// corrected centre (Algorithms 1 and 2) and the fitted cuboid's centre. See docs/WORKPLANE.md.
#include "command.h"
#include "exit_codes.h"

#include "camruler/io/image_loader.h"
#include "camruler/io/locate_annotation.h"
#include "camruler/media/image_encoding.h"
#include "camruler/plane/board_calibration.h"
#include "camruler/plane/locate.h"
#include "camruler/synth/workplane_scene.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>

namespace camruler::app {
namespace {

struct EvalLocateArgs {
  int images = 20;
  uint64_t seed = 1;
  std::string size = "1600x1200";
  double f_px = 1500;
  double tilt_min = 15, tilt_max = 40;
  double height_min = 10, height_max = 60;
  int boxes_max = 3;
  bool no_intrinsics = false;
  bool shadows = false;
  bool keep_shadows = false;
  int k = 0;
  std::string anchor = "half";
  std::string height = "edges";
  std::string finder = "sb";
  bool quiet = false;
  std::string dump;
  bool background = false;       // locate against the empty photo (background_difference)
  bool beside = false;           // boxes on the table beside the board (implies background)
  bool light_change = false;     // the empty photo under other light (exposure, colour, gradient)
  std::string dataset;           // plane_dev-format folder: NNNN.jpg, NNNN_empty.jpg, NNNN.json
  bool no_background = false;    // with --dataset: the board finder instead of the empty photo
  bool true_intrinsics = false;  // with --dataset: the renderer's K instead of the board's estimate
};

struct Errors {
  double dx = 0, dy = 0, err = 0;
};

Errors error_of(const cv::Point2d& got, const cv::Point2d& want) {
  const cv::Point2d d = got - want;
  return {std::abs(d.x), std::abs(d.y), std::hypot(d.x, d.y)};
}

struct Sum {
  double dx = 0, dy = 0, err = 0, worst = 0;
  int n = 0;
  void add(const Errors& e) {
    dx += e.dx, dy += e.dy, err += e.err, worst = std::max(worst, e.err), ++n;
  }
  std::string row(const char* name) const {
    char buf[160];
    if (n == 0)
      std::snprintf(buf, sizeof buf, "%-22s %8s %8s %8s %8s %5d\n", name, "-", "-", "-", "-", 0);
    else
      std::snprintf(buf, sizeof buf, "%-22s %8.3f %8.3f %8.3f %8.3f %5d\n", name, dx / n, dy / n,
                    err / n, worst, n);
    return buf;
  }
};

// One true box: its footprint centre in camruler's plane frame (mm), its size, and whether it
// stands on the board's squares.
struct TrueBox {
  cv::Point2d center_mm;
  double length_mm = 0, width_mm = 0, height_mm = 0;
  bool on_board = true;
};

// Table 3's rows summed over scenes, for all boxes and for those on / off the board.
struct Scores {
  Sum naive, ratio, corrected, corrected_reliable, corrected_pose, cuboid, cuboid_reliable,
      pose_reliable, size_err, height_err;
  Sum pose_on, pose_off, cuboid_on, cuboid_off;
  int truths = 0, truths_off = 0, missed = 0, spurious = 0, no_board = 0, unreliable = 0,
      scenes = 0;
  double locate_ms = 0;

  void add_scene(const std::string& name, const plane::LocateReport& report,
                 const std::vector<TrueBox>& boxes, double tilt_deg, bool quiet);
  void print(const EvalLocateArgs& a) const;
};

void Scores::add_scene(const std::string& name, const plane::LocateReport& report,
                       const std::vector<TrueBox>& boxes, double tilt_deg, bool quiet) {
  ++scenes;
  locate_ms += report.timings.total_ms;
  std::vector<bool> used(report.objects.size(), false);
  for (size_t t = 0; t < boxes.size(); ++t) {
    ++truths;
    const TrueBox& truth = boxes[t];
    truths_off += !truth.on_board;
    const cv::Point2d want = truth.center_mm;
    // The located object nearest to this box (by its best available centre), within 40 mm.
    int match = -1;
    double best = 40;
    for (size_t o = 0; o < report.objects.size(); ++o) {
      const auto& ob = report.objects[o];
      const cv::Point2d got = ob.cuboid ? ob.cuboid->center_in_plane
                                        : ob.corrected_center_mm.value_or(ob.naive_center_mm);
      if (!used[o] && cv::norm(got - want) < best) best = cv::norm(got - want), match = int(o);
    }
    if (match < 0) {
      ++missed;
      std::printf("%-5s %-3zu %6.1f %6.1f | missed%s\n", name.c_str(), t + 1, tilt_deg,
                  truth.height_mm, truth.on_board ? "" : " (off the board)");
      continue;
    }
    used[size_t(match)] = true;
    const plane::LocatedObject& ob = report.objects[size_t(match)];
    if (!ob.reliable) ++unreliable;
    const Errors en = error_of(ob.naive_center_mm, want);
    naive.add(en);
    ratio.add(error_of(ob.ratio_center_mm, want));
    char corr[64] = "        -", cub[64] = "        -", dims[64] = "-";
    if (ob.uniform_shift_center_mm) {
      const Errors e = error_of(*ob.uniform_shift_center_mm, want);
      corrected.add(e);
      if (ob.reliable) corrected_reliable.add(e);
      std::snprintf(corr, sizeof corr, "%7.2f %7.2f %7.2f", e.dx, e.dy, e.err);
    }
    char pose_err[32] = "     -";
    if (ob.corrected_pose_center_mm) {
      const Errors e = error_of(*ob.corrected_pose_center_mm, want);
      corrected_pose.add(e);
      (truth.on_board ? pose_on : pose_off).add(e);
      if (ob.reliable) pose_reliable.add(e);
      std::snprintf(pose_err, sizeof pose_err, "%6.2f", e.err);
    }
    if (ob.cuboid) {
      const Errors e = error_of(ob.cuboid->center_in_plane, want);
      cuboid.add(e);
      (truth.on_board ? cuboid_on : cuboid_off).add(e);
      if (ob.reliable) cuboid_reliable.add(e);
      std::snprintf(cub, sizeof cub, "%7.2f %7.2f %7.2f", e.dx, e.dy, e.err);
      const double dl = std::abs(ob.cuboid->length_mm - std::max(truth.length_mm, truth.width_mm));
      const double dw = std::abs(ob.cuboid->width_mm - std::min(truth.length_mm, truth.width_mm));
      const double dh = std::abs(ob.cuboid->height_mm - truth.height_mm);
      size_err.add({dl, dw, 0.5 * (dl + dw)});
      height_err.add({dh, 0, dh});
      std::snprintf(dims, sizeof dims, "%5.2f %5.2f %5.2f", dl, dw, dh);
    }
    if (!quiet)
      std::printf("%-5s %-3zu %6.1f %6.1f | %7.2f %7.2f %7.2f | %-23s | %-6s | %-23s | %s%s%s\n",
                  name.c_str(), t + 1, tilt_deg, truth.height_mm, en.dx, en.dy, en.err, corr,
                  pose_err, cub, dims, truth.on_board ? "" : "  (off the board)",
                  ob.reliable ? "" : "  (unreliable)");
  }
  for (size_t o = 0; o < used.size(); ++o) {
    if (used[o]) continue;
    ++spurious;
    if (!quiet) {
      const auto& ob = report.objects[o];
      std::printf("%-5s spurious object at (%.1f, %.1f) mm, box %dx%d px at (%d, %d)\n",
                  name.c_str(), ob.naive_center_mm.x, ob.naive_center_mm.y, ob.box_in_image.width,
                  ob.box_in_image.height, ob.box_in_image.x, ob.box_in_image.y);
    }
  }
}

void Scores::print(const EvalLocateArgs& a) const {
  std::printf(
      "\nTable 3 (ours): mean absolute error on the plane, mm, over %d boxes in %d images\n",
      naive.n, scenes + no_board);
  std::printf("%-22s %8s %8s %8s %8s %5s\n", "method", "dx", "dy", "error", "worst", "n");
  std::cout << naive.row("naive (silhouette)") << ratio.row("naive, ratio r only")
            << corrected.row("M-Calib uniform V_ul") << corrected_pose.row("M-Calib corrected")
            << cuboid.row("cuboid fit") << corrected_reliable.row("  uniform, reliable only")
            << pose_reliable.row("  corrected, reliable")
            << cuboid_reliable.row("  cuboid, reliable only");
  if (truths_off > 0)
    std::cout << pose_on.row("  corrected, on board") << pose_off.row("  corrected, off board")
              << cuboid_on.row("  cuboid, on board") << cuboid_off.row("  cuboid, off board");
  std::printf(
      "M-Calib corrected = the top face brought down by the pose from the height %s; M-Calib "
      "uniform V_ul = the paper's uniform image shift (anchor %s)\n",
      a.height == "edges" ? "fitted to E_u and E_l" : "read from V_ul", a.anchor.c_str());
  std::printf("paper (Table 3): traditional 12.54, regression 2.34, M-Calib 1.55 mm\n");
  if (size_err.n)
    std::printf("cuboid size: mean |dL| %.3f  |dW| %.3f  |dH| %.3f mm\n", size_err.dx / size_err.n,
                size_err.dy / size_err.n, height_err.dx / height_err.n);
  std::printf(
      "boxes %d (%d off the board), missed %d, spurious %d, unreliable %d, boards not found %d; "
      "locate %.1f ms/image mean\n",
      truths, truths_off, missed, spurious, unreliable, no_board, locate_ms / std::max(1, scenes));
}

void print_row_header() {
  std::printf("%-5s %-3s %6s %6s | %-23s | %-23s | %-6s | %-23s | %s\n", "image", "obj", "tilt",
              "h_mm", "naive dx dy err", "uniform V_ul dx dy err", "corr", "cuboid dx dy err",
              "cuboid L W H err");
}

int run_eval_locate_dataset(const EvalLocateArgs& a, const plane::LocateOptions& options);
cv::Mat empty_under_other_light(const synth::WorkplaneSceneSpec& spec, uint64_t seed);

int run_eval_locate(const EvalLocateArgs& a) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(a.size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 320 || h < 240 || w > 8000 || h > 8000) {
    std::cerr << "camruler eval locate: --size must be WIDTHxHEIGHT (320x240 to 8000x8000).\n";
    return kExitUsage;
  }
  if (a.images < 1 || a.images > 10000 || a.tilt_min < 0 || a.tilt_max > 60 ||
      a.tilt_min > a.tilt_max || a.height_min <= 0 || a.height_min > a.height_max ||
      a.boxes_max < 1 || a.k < 0) {
    std::cerr << "camruler eval locate: need 1 <= --images <= 10000, 0 <= --tilt-min <= --tilt-max "
                 "<= 60, 0 < --height-min <= --height-max, --boxes >= 1 and --k >= 0.\n";
    return kExitUsage;
  }
  const auto finder = plane::parse_board_finder(a.finder);
  if (!finder) {
    std::cerr << "camruler eval locate: --finder must be sb, classic or hough.\n";
    return kExitUsage;
  }
  if (a.height != "edges" && a.height != "shift") {
    std::cerr << "camruler eval locate: --height must be edges or shift.\n";
    return kExitUsage;
  }
  if (a.anchor != "top" && a.anchor != "half") {
    std::cerr << "camruler eval locate: --anchor must be top or half.\n";
    return kExitUsage;
  }
  synth::RandomWorkplaneOptions scene_options;
  scene_options.width = w, scene_options.height = h, scene_options.f_px = a.f_px * w / 1600.0;
  scene_options.min_tilt_deg = a.tilt_min, scene_options.max_tilt_deg = a.tilt_max;
  scene_options.min_height_mm = a.height_min, scene_options.max_height_mm = a.height_max;
  scene_options.max_boxes = a.boxes_max;
  scene_options.cast_shadows = a.shadows;
  scene_options.beside_board = a.beside;
  plane::LocateOptions locate_options;
  locate_options.k = a.k;
  locate_options.height_from_edges = a.height == "edges";
  locate_options.finding.remove_shadows = !a.keep_shadows;
  locate_options.anchor = a.anchor == "top" ? plane::CorrectionAnchor::kTopFace
                                            : plane::CorrectionAnchor::kSilhouetteHalf;

  if (!a.dataset.empty()) return run_eval_locate_dataset(a, locate_options);
  Scores scores;
  if (!a.quiet) print_row_header();
  for (int i = 0; i < a.images; ++i) {
    const uint64_t seed = a.seed + uint64_t(i);
    const synth::WorkplaneSceneSpec spec = synth::random_workplane_scene(scene_options, seed);
    const synth::WorkplaneScene empty = synth::render_workplane(spec, false);
    const synth::WorkplaneScene scene = synth::render_workplane(spec, true);
    const plane::BoardSpec board{spec.board_squares_x - 1, spec.board_squares_y - 1,
                                 spec.square_mm};
    const cv::Mat background = a.light_change ? empty_under_other_light(spec, seed) : empty.bgr;
    plane::BoardCalibrationOptions cal_options;
    cal_options.finder = *finder;
    if (!a.no_intrinsics)
      cal_options.intrinsics = CameraIntrinsics{empty.intrinsics, {}, empty.bgr.size()};
    const auto cal = plane::calibrate_board(empty.bgr, board, cal_options);
    if (!cal.calibration) {
      ++scores.no_board;
      std::printf("%-5d board not found: %s\n", i, cal.reason.c_str());
      continue;
    }
    const plane::PlaneCalibration& c = *cal.calibration;
    const plane::BoardFrame frame =
        plane::board_frame_from_grid(empty.grid_corners_in_image, board, c.origin, c.x_clockwise);
    auto to_plane = [&](const cv::Point2d& world) {
      const cv::Vec2d q = frame.plane_from_grid *
                          cv::Vec3d(world.x / spec.square_mm - 1, world.y / spec.square_mm - 1, 1);
      return cv::Point2d(q[0], q[1]);
    };
    const plane::LocateReport report =
        a.background || a.beside
            ? plane::locate_objects_against_background(c, scene.bgr, background, locate_options)
            : plane::locate_objects(c, scene.bgr, locate_options);
    if (!a.dump.empty()) {
      media::write_image(a.dump + "/scene_" + std::to_string(i) + ".png", scene.bgr);
      media::write_image(a.dump + "/empty_" + std::to_string(i) + ".png", empty.bgr);
      const cv::Mat annotated = io::annotate_locate(scene.bgr, c, report);
      media::write_image(a.dump + "/annotated_" + std::to_string(i) + ".png", annotated);
      for (const auto& ob : report.objects) {
        const cv::Rect r =
            (ob.box_in_image + cv::Size(40, 40) - cv::Point(20, 20)) & cv::Rect(0, 0, w, h);
        media::write_image(
            a.dump + "/object_" + std::to_string(i) + "_" + std::to_string(ob.id) + ".png",
            annotated(r));
      }
    }
    std::vector<TrueBox> truths;
    for (const auto& t : scene.boxes)
      truths.push_back({to_plane(t.box.center_in_board), t.box.length_mm, t.box.width_mm,
                        t.box.height_mm, !a.beside});
    scores.add_scene(std::to_string(i), report, truths, scene.tilt_deg, a.quiet);
  }
  scores.print(a);
  return (scores.missed || scores.no_board) ? kExitPartial : kExitOk;
}

// A plane_dev-format folder (the independent renderer's work-plane cells): NNNN.jpg with its
// empty cell NNNN_empty.jpg and truth NNNN.json (synth-gt/1). Each cell is calibrated on its
// empty photo like a user would (`plane calibrate`), then located against it; the truth is
// compared through the image: each true footprint centre goes through the truth's board
// homography into the image and through this calibration onto camruler's plane.
std::optional<std::string> read_text(const std::filesystem::path& p) {
  std::ifstream f(p);
  if (!f) return std::nullopt;
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

cv::Matx33d matx33(const nlohmann::json& j) {
  cv::Matx33d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = j.at(size_t(r)).at(size_t(c)).get<double>();
  return m;
}

// The empty cell rendered under other light than the photo with the boxes: another gradient
// and ambient share, then another exposure and white balance (a lamp, daylight, auto exposure).
cv::Mat empty_under_other_light(const synth::WorkplaneSceneSpec& spec, uint64_t seed) {
  std::mt19937_64 rng(seed * 31 + 7);
  auto uni = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  synth::WorkplaneSceneSpec other = spec;
  other.light_gradient = uni(-0.25, 0.25);
  other.ambient = std::clamp(spec.ambient * uni(0.8, 1.2), 0.3, 0.8);
  other.seed = seed + 1000003;  // its own sensor noise
  cv::Mat bgr = synth::render_workplane(other, false).bgr;
  const double exposure = uni(0.75, 1.25);
  std::vector<cv::Mat> channels;
  cv::split(bgr, channels);
  for (cv::Mat& c : channels) c.convertTo(c, CV_8U, exposure * uni(0.92, 1.08), uni(-4, 4));
  cv::merge(channels, bgr);
  return bgr;
}

int run_eval_locate_dataset(const EvalLocateArgs& a, const plane::LocateOptions& options) {
  namespace fs = std::filesystem;
  const char* me = "camruler eval locate: ";
  std::error_code ec;
  if (!fs::is_directory(a.dataset, ec)) {
    std::cerr << me << a.dataset << " is not a folder.\n";
    return kExitInput;
  }
  std::vector<fs::path> cells;
  for (const auto& e : fs::directory_iterator(a.dataset, ec)) {
    const fs::path p = e.path();
    if (p.extension() != ".json" || p.stem().string().find('_') != std::string::npos) continue;
    if (fs::exists(p.parent_path() / (p.stem().string() + ".jpg")) &&
        fs::exists(p.parent_path() / (p.stem().string() + "_empty.jpg")))
      cells.push_back(p);
  }
  std::sort(cells.begin(), cells.end());
  if (cells.empty()) {
    std::cerr << me << "no cells (NNNN.jpg, NNNN_empty.jpg, NNNN.json) in " << a.dataset << ".\n";
    return kExitInput;
  }
  const auto finder = plane::parse_board_finder(a.finder);
  Scores scores;
  if (!a.quiet) print_row_header();
  for (const fs::path& truth_path : cells) {
    const std::string name = truth_path.stem().string();
    nlohmann::json truth;
    try {
      truth = nlohmann::json::parse(read_text(truth_path).value_or(""));
      const auto& board_json = truth.at("board");
      const plane::BoardSpec board{board_json.at("inner_corners").at(0).get<int>(),
                                   board_json.at("inner_corners").at(1).get<int>(),
                                   board_json.at("square_mm").get<double>()};
      const cv::Matx33d image_from_board = matx33(board_json.at("H_board_mm_to_px_undistorted"));
      auto photo = io::load_image((truth_path.parent_path() / (name + ".jpg")).string());
      auto empty = io::load_image((truth_path.parent_path() / (name + "_empty.jpg")).string());
      if (!std::holds_alternative<cv::Mat>(photo) || !std::holds_alternative<cv::Mat>(empty)) {
        std::printf("%-5s photo unreadable\n", name.c_str());
        ++scores.no_board;
        continue;
      }
      const cv::Mat& empty_bgr = std::get<cv::Mat>(empty);
      plane::BoardCalibrationOptions cal_options;
      cal_options.finder = *finder;
      if (a.true_intrinsics) {
        CameraIntrinsics k;
        k.camera_matrix = matx33(truth.at("camera").at("K"));
        k.distortion = truth.at("camera").at("dist").get<std::vector<double>>();
        k.image_size = empty_bgr.size();
        cal_options.intrinsics = k;
      }
      const auto cal = plane::calibrate_board(empty_bgr, board, cal_options);
      if (!cal.calibration) {
        ++scores.no_board;
        std::printf("%-5s board not found in %s_empty.jpg: %s\n", name.c_str(), name.c_str(),
                    cal.reason.c_str());
        continue;
      }
      const plane::PlaneCalibration& c = *cal.calibration;
      const plane::LocateReport report =
          a.no_background ? plane::locate_objects(c, std::get<cv::Mat>(photo), options)
                          : plane::locate_objects_against_background(c, std::get<cv::Mat>(photo),
                                                                     empty_bgr, options);
      if (!report.ok()) std::printf("%-5s %s\n", name.c_str(), report.reason.c_str());
      if (!a.dump.empty())
        media::write_image(a.dump + "/annotated_" + name + ".png",
                           io::annotate_locate(std::get<cv::Mat>(photo), c, report));
      std::vector<TrueBox> boxes;
      const double sq = board.square_mm;
      for (const auto& o : truth.at("objects")) {
        if (o.value("class", "") != "object" && o.value("label", "") != "box") continue;
        const cv::Point2d in_board(o.at("center_board_mm").at(0).get<double>(),
                                   o.at("center_board_mm").at(1).get<double>());
        const cv::Vec3d px = image_from_board * cv::Vec3d(in_board.x, in_board.y, 1);
        const cv::Vec3d q = c.plane_from_image * cv::Vec3d(px[0] / px[2], px[1] / px[2], 1);
        TrueBox b;
        b.center_mm = {q[0] / q[2], q[1] / q[2]};
        b.length_mm = o.at("dims_mm").at("length").get<double>();
        b.width_mm = o.at("dims_mm").at("width").get<double>();
        b.height_mm = o.at("dims_mm").at("height").get<double>();
        // The squares span one square beyond the inner corners on every side.
        b.on_board = in_board.x > -sq && in_board.y > -sq && in_board.x < board.inner_cols * sq &&
                     in_board.y < board.inner_rows * sq;
        boxes.push_back(b);
      }
      scores.add_scene(name, report, boxes, truth.at("camera").value("tilt_deg", 0.0), a.quiet);
    } catch (const std::exception& e) {
      std::printf("%-5s truth unreadable (%s)\n", name.c_str(), e.what());
      ++scores.no_board;
    }
  }
  scores.print(a);
  return (scores.missed || scores.no_board) ? kExitPartial : kExitOk;
}

RunFn setup_eval_locate(CLI::App& sub) {
  auto args = std::make_shared<EvalLocateArgs>();
  sub.add_option("--images", args->images, "Generated scenes (default 20)");
  sub.add_option("--seed", args->seed, "First seed; scene i uses seed + i (default 1)");
  sub.add_option("--size", args->size, "Image size WxH (default 1600x1200)");
  sub.add_option("--tilt-min", args->tilt_min, "Camera tilt range, degrees (default 15..40)");
  sub.add_option("--tilt-max", args->tilt_max);
  sub.add_option("--height-min", args->height_min, "Box height range, mm (default 10..60)");
  sub.add_option("--height-max", args->height_max);
  sub.add_option("--boxes", args->boxes_max, "At most this many boxes per scene (default 3)");
  sub.add_flag("--no-intrinsics", args->no_intrinsics,
               "Do not give the true intrinsics: the pose is estimated from the board alone");
  sub.add_flag("--shadows", args->shadows, "Render cast shadows (harder; see docs/WORKPLANE.md)");
  sub.add_flag("--keep-shadows", args->keep_shadows,
               "Count cast shadows as part of the objects (locate without its shadow model)");
  sub.add_option(
      "--k", args->k,
      "Algorithm 2's candidate count (default 0: all of E_l; the paper: a neighbourhood)");
  sub.add_option("--anchor", args->anchor,
                 "half (silhouette centre + V_ul/2, default) or top (top face + V_ul)");
  sub.add_option("--height", args->height,
                 "Height for the corrected centre: edges (fitted to E_u and E_l, default) or "
                 "shift (read from V_ul)");
  sub.add_option("--finder", args->finder, "Board finder: sb (default), classic or hough");
  sub.add_flag("--quiet", args->quiet, "Only the summary table");
  sub.add_option("--dump", args->dump, "Write each scene and its annotation into this folder");
  sub.add_flag("--background", args->background,
               "Locate against the empty photo (objects found as what differs from it)");
  sub.add_flag("--beside", args->beside,
               "Boxes on the table beside the board, located against the empty photo");
  sub.add_flag("--light-change", args->light_change,
               "The empty photo under other light (gradient, ambient, exposure, white balance)");
  sub.add_option("--dataset", args->dataset,
                 "Score a folder of cells (NNNN.jpg, NNNN_empty.jpg, NNNN.json synth-gt/1) "
                 "instead of generated scenes: each calibrated on its empty photo and located "
                 "against it");
  sub.add_flag("--no-background", args->no_background,
               "With --dataset: find objects on the board only (no empty photo)");
  sub.add_flag("--true-intrinsics", args->true_intrinsics,
               "With --dataset: give the renderer's camera matrix (else estimated from the board)");
  return [args] { return run_eval_locate(*args); };
}

const bool registered = register_command(
    {"eval locate", "Table 3 of M-Calib on generated work-plane scenes: naive, corrected, cuboid",
     &setup_eval_locate});

}  // namespace
}  // namespace camruler::app
