// Stereo throughput on 640x480 pairs through camruler::stereo::StereoPipeline (what `stereo run`
// runs): YOLOv8n at 480 on every left frame (the paper's setting), detection every 3rd / 5th
// frame with the BoT-SORT tracker carrying the boxes in between, two frames in flight, and the
// stereo part alone (NCC matching + model, per object). Frames per second is the `fps` counter.
// rect:1 runs the network on the frame's aspect (480x384) instead of the square 480x480.
//
//   camruler_bench_stereo [--benchmark_filter=...]
//
// The left frame is ../shared/data/bus.jpg resized to 640x480 (a street scene with a bus and
// people); the right frame is the same photo moved 24 px left (a fronto-parallel scene), so the
// detector, the tracker and the matcher all do their real work. Needs
// ../shared/models/yolov8n-coco-opset12.onnx for the detector cases (skipped when absent).
#include "camruler/media/image_decoding.h"
#include "camruler/stereo/box_occlusion.h"
#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/ncc_matcher.h"
#include "camruler/stereo/object_extent.h"
#include "camruler/stereo/stereo_pipeline.h"

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <variant>

namespace {

namespace fs = std::filesystem;
const fs::path kShared = fs::path(__FILE__).parent_path().parent_path().parent_path() / "shared";
const fs::path kModel = kShared / "models" / "yolov8n-coco-opset12.onnx";
const fs::path kImage = kShared / "data" / "bus.jpg";

struct Pair {
  cv::Mat left, right, left_gray, right_gray;
};

const Pair& pair() {
  static const Pair p = [] {
    Pair q;
    cv::Mat photo = camruler::media::read_image(kImage.string());
    if (photo.empty()) {  // a textured stand-in without ../shared
      photo = cv::Mat(480, 640, CV_8UC3);
      cv::randu(photo, 0, 255);
      cv::GaussianBlur(photo, photo, cv::Size(0, 0), 2);
    }
    cv::resize(photo, q.left, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
    const cv::Matx23d shift(1, 0, -24, 0, 1, 0);
    cv::warpAffine(q.left, q.right, shift, q.left.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    cv::cvtColor(q.left, q.left_gray, cv::COLOR_BGR2GRAY);
    cv::cvtColor(q.right, q.right_gray, cv::COLOR_BGR2GRAY);
    return q;
  }();
  return p;
}

// Takes the next measured frame if one is ready, counting its matched objects with a distance.
bool pipeline_ready(camruler::stereo::StereoPipeline& pipeline, long& objects) {
  auto frame = pipeline.next_ready();
  if (!frame) return false;
  for (const auto& obj : frame->objects) objects += obj.estimate.has_value();
  return true;
}

// StereoPipeline options for the benchmark: the detector (at imgsz 480, the frame's aspect when
// rect), BoT-SORT, the whole-box NCC match (the paper's) and the pinhole model.
camruler::stereo::StereoPipelineOptions pipeline_options(int every, int workers, bool rect,
                                                         bool box3d = true) {
  camruler::stereo::StereoPipelineOptions o;
  camruler::stereo::DetectorObjects detector;
  detector.model_path = kModel.string();
  detector.input_size = 480;
  detector.square = !rect;
  o.objects = detector;
  o.detect_every = every;
  o.detect_workers = workers;
  o.model = camruler::stereo::DistanceModel::pinhole(550, 75);
  o.match.method = camruler::stereo::MatchMethod::kWholeBox;
  o.band_px = 3;
  o.measure_extent = box3d;
  return o;
}

// stereo run's work per frame through camruler::stereo::StereoPipeline: grey conversion of both
// sides, detection every `every` frames (the tracks' Kalman velocity carries the boxes in
// between), tracking, matching, model. With workers > 1 the detectors work ahead.
void run_pipeline(benchmark::State& state, int every, int workers, bool rect, bool box3d = true) {
  if (!fs::exists(kModel)) {
    state.SkipWithError("../shared/models/yolov8n-coco-opset12.onnx is absent");
    return;
  }
  auto made =
      camruler::stereo::StereoPipeline::create(pipeline_options(every, workers, rect, box3d));
  if (auto* e = std::get_if<camruler::stereo::PipelineError>(&made)) {
    state.SkipWithError(e->message.c_str());
    return;
  }
  auto& pipeline = std::get<camruler::stereo::StereoPipeline>(made);
  // One frame out per frame in, once the look-ahead is full.
  auto next_frame = [&](long& objects) {
    do {
      if (auto e = pipeline.push(pair().left, pair().right)) {
        state.SkipWithError(e->message.c_str());
        return false;
      }
    } while (!pipeline_ready(pipeline, objects));
    return true;
  };
  long frames = 0, objects = 0, untimed = 0;
  // The detectors are made at the first frame: that, and filling the look-ahead, is not timed.
  if (!next_frame(untimed)) return;
  for (auto _ : state) {
    if (!next_frame(objects)) return;
    ++frames;
  }
  state.counters["fps"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
  state.counters["objects_per_frame"] = double(objects) / double(std::max(1L, frames));
}

void BM_StereoPipeline(benchmark::State& state) {
  run_pipeline(state, int(state.range(0)), 1, state.range(1) != 0);
}
BENCHMARK(BM_StereoPipeline)
    ->ArgsProduct({{1, 3, 5}, {0, 1}})
    ->ArgNames({"detect_every", "rect"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0)
    ->UseRealTime();

// The same with the 3D extent of each object (box3d) off and on, in one run: its cost.
void BM_StereoPipelineBox3d(benchmark::State& state) {
  run_pipeline(state, int(state.range(0)), 1, true, state.range(1) != 0);
}
BENCHMARK(BM_StereoPipelineBox3d)
    ->ArgsProduct({{1, 5}, {0, 1}})
    ->ArgNames({"detect_every", "box3d"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0)
    ->UseRealTime();

// Every left frame detected, two frames in flight (detect::FrameParallelDetector: one detector
// per core, each single-threaded), the rest as in BM_StereoPipeline with the rectangular input.
// What `stereo run --detect-workers 2` does. Registered last: it sets OpenCV's thread count to 1.
void BM_StereoPipelineFrameParallel(benchmark::State& state) {
  run_pipeline(state, 1, int(state.range(0)), true);
}

// The stereo part alone: whole-box and patch NCC matching plus the model, for 6 boxes.
void BM_StereoMatchOnly(benchmark::State& state) {
  const auto method = state.range(0) ? camruler::stereo::MatchMethod::kPatches
                                     : camruler::stereo::MatchMethod::kWholeBox;
  camruler::stereo::MatchOptions options;
  options.method = method;
  options.max_disparity_px = 96;
  const std::vector<cv::Rect2d> boxes = {{60, 120, 90, 200},  {200, 150, 60, 150},
                                         {300, 80, 220, 200}, {420, 200, 50, 120},
                                         {500, 260, 80, 80},  {120, 300, 140, 100}};
  const auto model = camruler::stereo::DistanceModel::pinhole(550, 75);
  long frames = 0;
  for (auto _ : state) {
    for (const cv::Rect2d& box : boxes) {
      const auto m =
          camruler::stereo::match_in_right(pair().left_gray, pair().right_gray, box, options);
      benchmark::DoNotOptimize(model.estimate(m.disparity_px, box.width, box.height));
    }
    ++frames;
  }
  state.counters["fps"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StereoMatchOnly)->Arg(0)->Arg(1)->ArgName("patches")->Unit(benchmark::kMillisecond);

// The 3D extent alone (dense disparity, ground, box fit) of the same 6 boxes, matched untimed.
void BM_StereoExtentOnly(benchmark::State& state) {
  camruler::stereo::MatchOptions options;
  options.method = camruler::stereo::MatchMethod::kPatches;
  options.max_disparity_px = 96;
  const std::vector<cv::Rect2d> boxes = {{60, 120, 90, 200},  {200, 150, 60, 150},
                                         {300, 80, 220, 200}, {420, 200, 50, 120},
                                         {500, 260, 80, 80},  {120, 300, 140, 100}};
  const auto model = camruler::stereo::DistanceModel::pinhole(550, 75);
  const auto matches =
      camruler::stereo::match_boxes_in_right(pair().left_gray, pair().right_gray, boxes, options);
  long frames = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(camruler::stereo::measure_object_extents(
        pair().left_gray, pair().right_gray, boxes, matches, model, {319.5, 239.5}));
    ++frames;
  }
  state.counters["fps"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StereoExtentOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StereoPipelineFrameParallel)
    ->Arg(2)
    ->ArgName("workers")
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
