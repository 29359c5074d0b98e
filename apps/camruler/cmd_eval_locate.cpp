// `camruler eval locate`: M-Calib's Table 3 for our methods on generated work-plane scenes or on
// a plane_dev-format folder of another renderer's cells. Each generated scene is rendered twice
// from the same fixed camera: once empty (the board calibration photo, as a robot cell is
// calibrated once) and once with boxes; every box's footprint centre is compared with the naive
// centre, the paper's corrected centre (Algorithms 1 and 2) and the fitted cuboid's centre. The
// scoring is eval/locate_score.h, the cells' truth io/locate_dataset.h. See docs/WORKPLANE.md.
#include "command.h"
#include "exit_codes.h"
#include "locate_options.h"

#include "camruler/eval/locate_score.h"
#include "camruler/eval/locate_tally_text.h"
#include "camruler/eval/locate_truth.h"
#include "camruler/io/locate_annotation.h"
#include "camruler/io/locate_dataset.h"
#include "camruler/media/image_encoding.h"
#include "camruler/plane/board_calibration.h"
#include "camruler/plane/locate_pipeline.h"
#include "camruler/synth/workplane_scene.h"

#include <cstdio>
#include <iostream>
#include <memory>

namespace camruler::app {
namespace {

struct Run {
  const EvalLocateArgs& a;
  plane::LocateOptions options;
  plane::BoardFinder finder;
  eval::LocateTally tally;

  void score(const std::string& name, double tilt_deg, const plane::LocateReport& report,
             const std::vector<eval::TrueBox>& truths) {
    const eval::LocateSceneScore s = eval::score_locate_scene(report, truths);
    tally.add(s, truths, report);
    std::cout << eval::locate_scene_rows(name, tilt_deg, truths, s, report, a.quiet);
  }
  int finish() {
    std::cout << eval::locate_table_text(tally, a.height == "edges", a.anchor) << std::flush;
    return (tally.missed || tally.no_board) ? kExitPartial : kExitOk;
  }
};

int run_generated(Run& run, int w, int h) {
  const EvalLocateArgs& a = run.a;
  synth::RandomWorkplaneOptions scene_options;
  scene_options.width = w, scene_options.height = h, scene_options.f_px = a.f_px * w / 1600.0;
  scene_options.min_tilt_deg = a.tilt_min, scene_options.max_tilt_deg = a.tilt_max;
  scene_options.min_height_mm = a.height_min, scene_options.max_height_mm = a.height_max;
  scene_options.max_boxes = a.boxes_max;
  scene_options.cast_shadows = a.shadows;
  scene_options.beside_board = a.beside;
  if (!a.quiet) std::cout << eval::locate_row_header();
  for (int i = 0; i < a.images; ++i) {
    const uint64_t seed = a.seed + uint64_t(i);
    const synth::WorkplaneSceneSpec spec = synth::random_workplane_scene(scene_options, seed);
    const synth::WorkplaneScene empty = synth::render_workplane(spec, false);
    const synth::WorkplaneScene scene = synth::render_workplane(spec, true);
    const plane::BoardSpec board{spec.board_squares_x - 1, spec.board_squares_y - 1,
                                 spec.square_mm};
    plane::BoardCalibrationOptions cal_options;
    cal_options.finder = run.finder;
    if (!a.no_intrinsics)
      cal_options.intrinsics = CameraIntrinsics{empty.intrinsics, {}, empty.bgr.size()};
    const auto cal = plane::calibrate_board(empty.bgr, board, cal_options);
    if (!cal.calibration) {
      ++run.tally.no_board;
      std::printf("%-5d board not found: %s\n", i, cal.reason.c_str());
      continue;
    }
    const plane::PlaneCalibration& c = *cal.calibration;
    plane::ObjectSource source;
    if (a.background || a.beside)
      source = plane::BackgroundSource{
          a.light_change ? synth::render_empty_under_other_light(spec, seed) : empty.bgr};
    const plane::LocateReport report = plane::locate_photo(c, scene.bgr, source, run.options);
    if (!a.dump.empty())
      io::write_locate_dump(a.dump, std::to_string(i), scene.bgr, empty.bgr, c, report);
    run.score(std::to_string(i), scene.tilt_deg, report,
              eval::true_boxes_in_plane(spec, empty, scene, c, !a.beside));
  }
  return run.finish();
}

void score_cell(Run& run, const std::filesystem::path& truth_path) {
  const EvalLocateArgs& a = run.a;
  const std::string name = truth_path.stem().string();
  io::LocateCellOptions options{run.finder, a.true_intrinsics, !a.no_background, run.options};
  auto located = io::locate_cell(truth_path, options);
  if (auto* e = std::get_if<std::string>(&located)) {
    std::printf("%-5s %s\n", name.c_str(), e->c_str());
    ++run.tally.no_board;
    return;
  }
  const io::LocatedCell& cell = std::get<io::LocatedCell>(located);
  if (!cell.report.ok()) std::printf("%-5s %s\n", name.c_str(), cell.report.reason.c_str());
  if (!a.dump.empty())
    media::write_image(a.dump + "/annotated_" + name + ".png",
                       io::annotate_locate(cell.photo, cell.calibration, cell.report));
  run.score(name, cell.truth.tilt_deg, cell.report, cell.true_boxes);
}

int run_dataset(Run& run) {
  auto cells = io::list_locate_cells(run.a.dataset);
  if (auto* e = std::get_if<std::string>(&cells)) {
    std::cerr << "camruler eval locate: " << *e << ".\n";
    return kExitInput;
  }
  if (!run.a.quiet) std::cout << eval::locate_row_header();
  for (const auto& truth_path : std::get<std::vector<std::filesystem::path>>(cells))
    score_cell(run, truth_path);
  return run.finish();
}

int run_eval_locate(const EvalLocateArgs& a) {
  const char* me = "camruler eval locate: ";
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(a.size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 320 || h < 240 || w > 8000 || h > 8000) {
    std::cerr << me << "--size must be WIDTHxHEIGHT (320x240 to 8000x8000).\n";
    return kExitUsage;
  }
  if (a.images < 1 || a.images > 10000 || a.tilt_min < 0 || a.tilt_max > 60 ||
      a.tilt_min > a.tilt_max || a.height_min <= 0 || a.height_min > a.height_max ||
      a.boxes_max < 1 || a.k < 0) {
    std::cerr << me
              << "need 1 <= --images <= 10000, 0 <= --tilt-min <= --tilt-max <= 60, 0 < "
                 "--height-min <= --height-max, --boxes >= 1 and --k >= 0.\n";
    return kExitUsage;
  }
  const auto finder = plane::parse_board_finder(a.finder);
  if (!finder) {
    std::cerr << me << "--finder must be sb, classic or hough.\n";
    return kExitUsage;
  }
  if (a.height != "edges" && a.height != "shift") {
    std::cerr << me << "--height must be edges or shift.\n";
    return kExitUsage;
  }
  const auto anchor = plane::parse_correction_anchor(a.anchor);
  if (!anchor) {
    std::cerr << me << "--anchor must be top or half.\n";
    return kExitUsage;
  }
  Run run{a, {}, *finder, {}};
  run.options.k = a.k;
  run.options.height_from_edges = a.height == "edges";
  run.options.finding.remove_shadows = !a.keep_shadows;
  run.options.anchor = *anchor;
  if (const std::string problem = plane::locate_options_problem(run.options); !problem.empty()) {
    std::cerr << me << problem << ".\n";
    return kExitUsage;
  }
  return a.dataset.empty() ? run_generated(run, w, h) : run_dataset(run);
}
RunFn setup_eval_locate(CLI::App& sub) {
  auto args = std::make_shared<EvalLocateArgs>();
  add_eval_locate_options(sub, *args);
  return [args] { return run_eval_locate(*args); };
}

const bool registered = register_command(
    {"eval locate", "Table 3 of M-Calib on generated work-plane scenes: naive, corrected, cuboid",
     &setup_eval_locate});

}  // namespace
}  // namespace camruler::app
