// Work-plane localization speed: M-Calib's correction step (Algorithms 1 and 2) per object, the
// whole `locate` on a 2592x1944 photo (the paper's camera), on the board and against the empty
// cell's photo (boxes beside the board), and the board finders.
// Scenes are generated (synth/workplane_scene.h) once: boxes 10-60 mm tall, 15-40 degrees tilt.
//
//   camruler_bench_plane [--benchmark_filter=Correction|Locate|AgainstBackground|Board]
//
// Counters: objects per image, E_u and E_l sizes, and the pose-corrected and cuboid errors (mm)
// of the benchmarked scene, so that speed is never read without accuracy.
#include "camruler/plane/board_calibration.h"
#include "camruler/plane/edge_shift.h"
#include "camruler/plane/locate.h"
#include "camruler/synth/workplane_scene.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

namespace {

using namespace camruler;

struct Fixture {
  synth::WorkplaneSceneSpec spec;
  synth::WorkplaneScene empty, scene;
  plane::PlaneCalibration cal;
  plane::LocateReport report;
  double pose_err = 0, cuboid_err = 0;
};

const Fixture& fixture(int width, int height) {
  static std::map<int, Fixture> cache;
  auto it = cache.find(width);
  if (it != cache.end()) return it->second;
  Fixture f;
  synth::RandomWorkplaneOptions o;
  o.width = width, o.height = height, o.f_px = 1500.0 * width / 1600;
  o.min_boxes = 3, o.max_boxes = 3;
  f.spec = synth::random_workplane_scene(o, 3);
  f.empty = synth::render_workplane(f.spec, false);
  f.scene = synth::render_workplane(f.spec, true);
  plane::BoardCalibrationOptions co;
  co.intrinsics = CameraIntrinsics{f.empty.intrinsics, {}, f.empty.bgr.size()};
  const plane::BoardSpec board{f.spec.board_squares_x - 1, f.spec.board_squares_y - 1,
                               f.spec.square_mm};
  f.cal = *plane::calibrate_board(f.empty.bgr, board, co).calibration;
  f.report = plane::locate_objects(f.cal, f.scene.bgr, {});
  const plane::BoardFrame frame = plane::board_frame_from_grid(f.empty.grid_corners_in_image, board,
                                                               f.cal.origin, f.cal.x_clockwise);
  int n = 0;
  for (const auto& truth : f.scene.boxes) {
    const cv::Vec2d q =
        frame.plane_from_grid * cv::Vec3d(truth.box.center_in_board.x / board.square_mm - 1,
                                          truth.box.center_in_board.y / board.square_mm - 1, 1);
    const cv::Point2d want(q[0], q[1]);
    const plane::LocatedObject* best = nullptr;
    for (const auto& ob : f.report.objects)
      if (!best || cv::norm(ob.naive_center_mm - want) < cv::norm(best->naive_center_mm - want))
        best = &ob;
    if (!best || !best->corrected_pose_center_mm || !best->cuboid) continue;
    f.pose_err += cv::norm(*best->corrected_pose_center_mm - want);
    f.cuboid_err += cv::norm(best->cuboid->center_in_plane - want);
    ++n;
  }
  if (n) f.pose_err /= n, f.cuboid_err /= n;
  return cache.emplace(width, std::move(f)).first->second;
}

// Algorithms 1 and 2 on every object's E_u and E_l; time per object.
void BM_CorrectionStep(benchmark::State& state) {
  const Fixture& f = fixture(int(state.range(0)), int(state.range(1)));
  size_t eu = 0, el = 0, objects = 0;
  for (const auto& o : f.report.objects)
    if (!o.upper_edge.empty()) eu += o.upper_edge.size(), el += o.lower_edge.size(), ++objects;
  if (objects == 0) {
    state.SkipWithError("no object with a visible side");
    return;
  }
  for (auto _ : state) {
    for (const auto& o : f.report.objects) {
      if (o.upper_edge.empty()) continue;
      auto initial = plane::largest_min_distance_shift(o.upper_edge, o.lower_edge);
      auto refined = plane::refine_shift(o.upper_edge, o.lower_edge, *initial, int(state.range(2)));
      benchmark::DoNotOptimize(refined);
    }
  }
  state.SetItemsProcessed(int64_t(state.iterations() * objects));
  state.counters["objects"] = double(objects);
  state.counters["E_u_pts"] = double(eu) / objects;
  state.counters["E_l_pts"] = double(el) / objects;
  state.counters["ms_per_object"] = benchmark::Counter(
      double(objects), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
// Third argument: Algorithm 2's k (0: all of E_l, the default of locate; 200: the paper's
// neighbourhood).
BENCHMARK(BM_CorrectionStep)
    ->Args({1600, 1200, 0})
    ->Args({2592, 1944, 0})
    ->Args({2592, 1944, 200})
    ->Unit(benchmark::kMillisecond);

// The pose-corrected centre's height search (height_from_edges) per object.
void BM_HeightFromEdges(benchmark::State& state) {
  const Fixture& f = fixture(int(state.range(0)), int(state.range(1)));
  size_t objects = 0;
  for (const auto& o : f.report.objects) objects += !o.upper_edge.empty();
  if (objects == 0) {
    state.SkipWithError("no object with a visible side");
    return;
  }
  for (auto _ : state)
    for (const auto& o : f.report.objects) {
      if (o.upper_edge.empty()) continue;
      auto h = plane::height_from_edges(f.cal, o.upper_edge, o.lower_edge, {});
      benchmark::DoNotOptimize(h);
    }
  state.counters["ms_per_object"] = benchmark::Counter(
      double(objects), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_HeightFromEdges)->Args({2592, 1944})->Unit(benchmark::kMillisecond);

// Mean time of each step over the iterations, and the scene's accuracy beside it.
void report_steps(benchmark::State& state, const plane::LocateTimings& sum, double pose_err,
                  double cuboid_err) {
  const double n = double(state.iterations());
  state.counters["find_ms"] = sum.find_ms / n;
  state.counters["segment_ms"] = sum.segment_ms / n;
  state.counters["correct_ms"] = sum.correct_ms / n;
  state.counters["cuboid_ms"] = sum.cuboid_ms / n;
  state.counters["pose_err_mm"] = pose_err;
  state.counters["cuboid_err_mm"] = cuboid_err;
}

void BM_Locate(benchmark::State& state) {
  const Fixture& f = fixture(int(state.range(0)), int(state.range(1)));
  plane::LocateTimings sum;
  for (auto _ : state) {
    const plane::LocateReport r = plane::locate_objects(f.cal, f.scene.bgr, {});
    sum.find_ms += r.timings.find_ms, sum.segment_ms += r.timings.segment_ms;
    sum.correct_ms += r.timings.correct_ms, sum.cuboid_ms += r.timings.cuboid_ms;
    benchmark::DoNotOptimize(r);
  }
  state.counters["objects"] = double(f.report.objects.size());
  report_steps(state, sum, f.pose_err, f.cuboid_err);
}
BENCHMARK(BM_Locate)->Args({1600, 1200})->Args({2592, 1944})->Unit(benchmark::kMillisecond);

// Boxes beside the board, found against the empty cell's photo taken under other light (10%
// brighter, warmer): background_difference.h, then the same steps.
struct BesideFixture {
  plane::PlaneCalibration cal;
  cv::Mat scene, background;
  size_t truths = 0, found = 0;
  double pose_err = 0, cuboid_err = 0;
};

const BesideFixture& beside_fixture() {
  static const BesideFixture fixture = [] {
    BesideFixture f;
    synth::RandomWorkplaneOptions o;
    o.width = 2592, o.height = 1944, o.f_px = 1500.0 * 2592 / 1600;
    o.min_boxes = 3, o.max_boxes = 3;
    o.beside_board = true;
    const synth::WorkplaneSceneSpec spec = synth::random_workplane_scene(o, 5);
    const synth::WorkplaneScene empty = synth::render_workplane(spec, false);
    const synth::WorkplaneScene scene = synth::render_workplane(spec, true);
    f.scene = scene.bgr;
    std::vector<cv::Mat> channels;
    cv::split(empty.bgr, channels);
    for (int c = 0; c < 3; ++c)
      channels[size_t(c)].convertTo(channels[size_t(c)], CV_8U, 1.05 + 0.05 * c);
    cv::merge(channels, f.background);
    plane::BoardCalibrationOptions co;
    co.intrinsics = CameraIntrinsics{empty.intrinsics, {}, empty.bgr.size()};
    const plane::BoardSpec board{spec.board_squares_x - 1, spec.board_squares_y - 1,
                                 spec.square_mm};
    f.cal = *plane::calibrate_board(empty.bgr, board, co).calibration;
    const plane::LocateReport report =
        plane::locate_objects_against_background(f.cal, f.scene, f.background, {});
    const plane::BoardFrame frame = plane::board_frame_from_grid(empty.grid_corners_in_image, board,
                                                                 f.cal.origin, f.cal.x_clockwise);
    f.truths = scene.boxes.size();
    for (const auto& truth : scene.boxes) {
      const cv::Vec2d q =
          frame.plane_from_grid * cv::Vec3d(truth.box.center_in_board.x / board.square_mm - 1,
                                            truth.box.center_in_board.y / board.square_mm - 1, 1);
      const cv::Point2d want(q[0], q[1]);
      for (const auto& ob : report.objects)
        if (ob.cuboid && ob.corrected_pose_center_mm &&
            cv::norm(ob.cuboid->center_in_plane - want) < 40) {
          f.pose_err += cv::norm(*ob.corrected_pose_center_mm - want);
          f.cuboid_err += cv::norm(ob.cuboid->center_in_plane - want);
          ++f.found;
          break;
        }
    }
    if (f.found) f.pose_err /= double(f.found), f.cuboid_err /= double(f.found);
    return f;
  }();
  return fixture;
}

void BM_LocateAgainstBackground(benchmark::State& state) {
  const BesideFixture& f = beside_fixture();
  plane::LocateTimings sum;
  size_t objects = 0;
  for (auto _ : state) {
    const plane::LocateReport r =
        plane::locate_objects_against_background(f.cal, f.scene, f.background, {});
    sum.find_ms += r.timings.find_ms, sum.segment_ms += r.timings.segment_ms;
    sum.correct_ms += r.timings.correct_ms, sum.cuboid_ms += r.timings.cuboid_ms;
    objects = r.objects.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["boxes"] = double(f.truths);
  state.counters["objects"] = double(objects);
  report_steps(state, sum, f.pose_err, f.cuboid_err);
}
BENCHMARK(BM_LocateAgainstBackground)->Unit(benchmark::kMillisecond);

void BM_BoardCalibration(benchmark::State& state) {
  const Fixture& f = fixture(2592, 1944);
  plane::BoardCalibrationOptions co;
  co.finder = plane::BoardFinder(state.range(0));
  const plane::BoardSpec board{f.spec.board_squares_x - 1, f.spec.board_squares_y - 1,
                               f.spec.square_mm};
  double rms = 0;
  for (auto _ : state) {
    auto r = plane::calibrate_board(f.empty.bgr, board, co);
    rms = r.calibration ? r.calibration->rms_mm : -1;
    benchmark::DoNotOptimize(r);
  }
  state.SetLabel(plane::board_finder_name(co.finder));
  state.counters["rms_mm"] = rms;
}
BENCHMARK(BM_BoardCalibration)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
