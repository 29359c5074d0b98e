// `camruler eval locate`: M-Calib's Table 3 for our methods on generated work-plane scenes.
// Each scene is rendered twice from the same fixed camera: once empty (the board calibration
// photo, as a robot cell is calibrated once) and once with boxes; every box's footprint centre
// is compared with the naive centre (silhouette centre mapped to the plane), the paper's
// corrected centre (Algorithms 1 and 2) and the fitted cuboid's centre. See docs/WORKPLANE.md.
#include "command.h"
#include "exit_codes.h"

#include "camruler/io/locate_annotation.h"
#include "camruler/plane/board_calibration.h"
#include "camruler/plane/locate.h"
#include "camruler/synth/workplane_scene.h"

#include <opencv2/imgcodecs.hpp>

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
  plane::LocateOptions locate_options;
  locate_options.k = a.k;
  locate_options.height_from_edges = a.height == "edges";
  locate_options.finding.remove_shadows = !a.keep_shadows;
  locate_options.anchor = a.anchor == "top" ? plane::CorrectionAnchor::kTopFace
                                            : plane::CorrectionAnchor::kSilhouetteHalf;

  Sum naive, ratio, corrected, corrected_reliable, corrected_pose, cuboid, cuboid_reliable,
      pose_reliable, size_err, height_err;
  int truths = 0, missed = 0, spurious = 0, no_board = 0, unreliable = 0;
  double locate_ms = 0;
  if (!a.quiet) {
    std::printf("%-5s %-3s %6s %6s | %-23s | %-23s | %-6s | %-23s | %s\n", "image", "obj", "tilt",
                "h_mm", "naive dx dy err", "uniform V_ul dx dy err", "corr", "cuboid dx dy err",
                "cuboid L W H err");
  }
  for (int i = 0; i < a.images; ++i) {
    const uint64_t seed = a.seed + uint64_t(i);
    const synth::WorkplaneSceneSpec spec = synth::random_workplane_scene(scene_options, seed);
    const synth::WorkplaneScene empty = synth::render_workplane(spec, false);
    const synth::WorkplaneScene scene = synth::render_workplane(spec, true);
    const plane::BoardSpec board{spec.board_squares_x - 1, spec.board_squares_y - 1,
                                 spec.square_mm};
    plane::BoardCalibrationOptions cal_options;
    cal_options.finder = *finder;
    if (!a.no_intrinsics)
      cal_options.intrinsics = plane::CameraIntrinsics{empty.intrinsics, {}, empty.bgr.size()};
    const auto cal = plane::calibrate_board(empty.bgr, board, cal_options);
    if (!cal.calibration) {
      ++no_board;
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
    const plane::LocateReport report = plane::locate_objects(c, scene.bgr, locate_options);
    locate_ms += report.timings.total_ms;
    if (!a.dump.empty()) {
      cv::imwrite(a.dump + "/scene_" + std::to_string(i) + ".png", scene.bgr);
      cv::imwrite(a.dump + "/empty_" + std::to_string(i) + ".png", empty.bgr);
      const cv::Mat annotated = io::annotate_locate(scene.bgr, c, report);
      cv::imwrite(a.dump + "/annotated_" + std::to_string(i) + ".png", annotated);
      for (const auto& ob : report.objects) {
        const cv::Rect r =
            (ob.box_in_image + cv::Size(40, 40) - cv::Point(20, 20)) & cv::Rect(0, 0, w, h);
        cv::imwrite(a.dump + "/object_" + std::to_string(i) + "_" + std::to_string(ob.id) + ".png",
                    annotated(r));
      }
    }
    std::vector<bool> used(report.objects.size(), false);
    for (size_t t = 0; t < scene.boxes.size(); ++t) {
      ++truths;
      const auto& truth = scene.boxes[t];
      const cv::Point2d want = to_plane(truth.box.center_in_board);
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
        std::printf("%-5d %-3zu %6.1f %6.1f | missed\n", i, t + 1, scene.tilt_deg,
                    truth.box.height_mm);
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
        if (ob.reliable) pose_reliable.add(e);
        std::snprintf(pose_err, sizeof pose_err, "%6.2f", e.err);
      }
      if (ob.cuboid) {
        const Errors e = error_of(ob.cuboid->center_in_plane, want);
        cuboid.add(e);
        if (ob.reliable) cuboid_reliable.add(e);
        std::snprintf(cub, sizeof cub, "%7.2f %7.2f %7.2f", e.dx, e.dy, e.err);
        const double dl =
            std::abs(ob.cuboid->length_mm - std::max(truth.box.length_mm, truth.box.width_mm));
        const double dw =
            std::abs(ob.cuboid->width_mm - std::min(truth.box.length_mm, truth.box.width_mm));
        const double dh = std::abs(ob.cuboid->height_mm - truth.box.height_mm);
        size_err.add({dl, dw, 0.5 * (dl + dw)});
        height_err.add({dh, 0, dh});
        std::snprintf(dims, sizeof dims, "%5.2f %5.2f %5.2f", dl, dw, dh);
      }
      if (!a.quiet)
        std::printf("%-5d %-3zu %6.1f %6.1f | %7.2f %7.2f %7.2f | %-23s | %-6s | %-23s | %s%s\n", i,
                    t + 1, scene.tilt_deg, truth.box.height_mm, en.dx, en.dy, en.err, corr,
                    pose_err, cub, dims, ob.reliable ? "" : "  (unreliable)");
    }
    for (bool u : used) spurious += !u;
  }
  std::printf(
      "\nTable 3 (ours): mean absolute error on the plane, mm, over %d boxes in %d images\n",
      naive.n, a.images);
  std::printf("%-22s %8s %8s %8s %8s %5s\n", "method", "dx", "dy", "error", "worst", "n");
  std::cout << naive.row("naive (silhouette)") << ratio.row("naive, ratio r only")
            << corrected.row("M-Calib uniform V_ul") << corrected_pose.row("M-Calib corrected")
            << cuboid.row("cuboid fit") << corrected_reliable.row("  uniform, reliable only")
            << pose_reliable.row("  corrected, reliable")
            << cuboid_reliable.row("  cuboid, reliable only");
  std::printf(
      "M-Calib corrected = the top face brought down by the pose from the height %s; M-Calib "
      "uniform V_ul = the paper's uniform image shift (anchor %s)\n",
      a.height == "edges" ? "fitted to E_u and E_l" : "read from V_ul", a.anchor.c_str());
  std::printf("paper (Table 3): traditional 12.54, regression 2.34, M-Calib 1.55 mm\n");
  if (size_err.n)
    std::printf("cuboid size: mean |dL| %.3f  |dW| %.3f  |dH| %.3f mm\n", size_err.dx / size_err.n,
                size_err.dy / size_err.n, height_err.dx / height_err.n);
  std::printf(
      "boxes %d, missed %d, spurious %d, unreliable %d, boards not found %d; locate %.1f ms/image "
      "mean\n",
      truths, missed, spurious, unreliable, no_board, locate_ms / std::max(1, a.images - no_board));
  return (missed || no_board) ? kExitPartial : kExitOk;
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
  return [args] { return run_eval_locate(*args); };
}

const bool registered = register_command(
    {"eval locate", "Table 3 of M-Calib on generated work-plane scenes: naive, corrected, cuboid",
     &setup_eval_locate});

}  // namespace
}  // namespace camruler::app
