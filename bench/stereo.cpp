// Stereo throughput on 640x480 pairs: YOLOv8n at 480 on every left frame (the paper's setting),
// detection every 3rd / 5th frame with the BoT-SORT tracker carrying the boxes in between, and the
// stereo part alone (NCC matching + model, per object). Frames per second is the `fps` counter.
// rect:1 runs the network on the frame's aspect (480x384) instead of the square 480x480.
//
//   camruler_bench_stereo [--benchmark_filter=...]
//
// The left frame is ../shared/data/bus.jpg resized to 640x480 (a street scene with a bus and
// people); the right frame is the same photo moved 24 px left (a fronto-parallel scene), so the
// detector, the tracker and the matcher all do their real work. Needs
// ../shared/models/yolov8n-coco-opset12.onnx for the detector cases (skipped when absent).
#include "camruler/detect/frame_parallel_detector.h"
#include "camruler/detect/letterbox.h"
#include "camruler/detect/yolo_detector.h"
#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/ncc_matcher.h"
#include "camruler/track/tracker.h"

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <deque>
#include <filesystem>
#include <future>
#include <memory>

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
    cv::Mat photo = cv::imread(kImage.string());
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

// rect: the frame's aspect at imgsz 480 (480x384 for 640x480, what Ultralytics' predictor runs on
// video), else the square 480x480 input.
std::unique_ptr<camruler::detect::YoloDetector> make_detector(benchmark::State& state, bool rect) {
  if (!fs::exists(kModel)) {
    state.SkipWithError("../shared/models/yolov8n-coco-opset12.onnx is absent");
    return nullptr;
  }
  camruler::detect::YoloOptions options;
  options.model_path = kModel.string();
  options.input_size = 480;
  if (rect) {
    const cv::Size input = camruler::detect::rect_input_size(pair().left.size(), 480);
    options.input_size = input.width;
    options.input_height = input.height;
  }
  std::string error;
  auto detector = camruler::detect::YoloDetector::create(options, &error);
  if (!detector) state.SkipWithError(error.c_str());
  return detector;
}

// Matching and the model for every box, as stereo run does after detection.
int measure(const std::vector<cv::Rect2d>& boxes, const camruler::stereo::DistanceModel& model) {
  int matched = 0;
  for (const cv::Rect2d& box : boxes) {
    const auto m = camruler::stereo::match_in_right(pair().left_gray, pair().right_gray, box);
    if (m.matched && model.estimate(m.disparity_px, box.width, box.height)) ++matched;
  }
  return matched;
}

// One stereo frame: grey conversion of both sides, detection every `every` frames, tracking,
// matching, model. Between detections the tracks move on with their Kalman velocity.
void BM_StereoPipeline(benchmark::State& state) {
  const int every = int(state.range(0));
  auto detector = make_detector(state, state.range(1) != 0);
  if (!detector) return;
  auto tracker = camruler::track::make_tracker(camruler::track::TrackerConfig::botsort());
  const auto model = camruler::stereo::DistanceModel::pinhole(550, 75);
  std::vector<camruler::track::TrackedObject> carried;
  long frame = 0, objects = 0;
  for (auto _ : state) {
    cv::Mat lg, rg;
    cv::cvtColor(pair().left, lg, cv::COLOR_BGR2GRAY);
    cv::cvtColor(pair().right, rg, cv::COLOR_BGR2GRAY);
    std::vector<cv::Rect2d> boxes;
    if (frame % every == 0) {
      carried = tracker->update(detector->detect(pair().left), pair().left);
    } else {
      for (auto& t : carried) {
        t.box_in_image.x += t.velocity_px_per_frame.x;
        t.box_in_image.y += t.velocity_px_per_frame.y;
      }
    }
    for (const auto& t : carried) boxes.push_back(t.box_in_image);
    objects += measure(boxes, model);
    benchmark::DoNotOptimize(lg.data);
    ++frame;
  }
  state.counters["fps"] = benchmark::Counter(double(frame), benchmark::Counter::kIsRate);
  state.counters["objects_per_frame"] = double(objects) / double(std::max(1L, frame));
}
BENCHMARK(BM_StereoPipeline)
    ->ArgsProduct({{1, 3, 5}, {0, 1}})
    ->ArgNames({"detect_every", "rect"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0)
    ->UseRealTime();

// Every left frame detected, two frames in flight (detect::FrameParallelDetector: one detector
// per core, each single-threaded), the rest as in BM_StereoPipeline with the rectangular input.
// What `stereo run --detect-workers 2` does. Registered last: it sets OpenCV's thread count to 1.
void BM_StereoPipelineFrameParallel(benchmark::State& state) {
  const int workers = int(state.range(0));
  if (!fs::exists(kModel)) {
    state.SkipWithError("../shared/models/yolov8n-coco-opset12.onnx is absent");
    return;
  }
  camruler::detect::YoloOptions options;
  options.model_path = kModel.string();
  const cv::Size input = camruler::detect::rect_input_size(pair().left.size(), 480);
  options.input_size = input.width;
  options.input_height = input.height;
  std::string error;
  auto pool = camruler::detect::FrameParallelDetector::create(options, workers, &error);
  if (!pool) {
    state.SkipWithError(error.c_str());
    return;
  }
  auto tracker = camruler::track::make_tracker(camruler::track::TrackerConfig::botsort());
  const auto model = camruler::stereo::DistanceModel::pinhole(550, 75);
  std::deque<std::future<std::vector<camruler::detect::Detection>>> in_flight;
  long frames = 0, objects = 0;
  for (auto _ : state) {
    while (int(in_flight.size()) < workers) in_flight.push_back(pool->submit(pair().left));
    const auto found = in_flight.front().get();
    in_flight.pop_front();
    cv::Mat lg, rg;
    cv::cvtColor(pair().left, lg, cv::COLOR_BGR2GRAY);
    cv::cvtColor(pair().right, rg, cv::COLOR_BGR2GRAY);
    std::vector<cv::Rect2d> boxes;
    for (const auto& t : tracker->update(found, pair().left)) boxes.push_back(t.box_in_image);
    objects += measure(boxes, model);
    benchmark::DoNotOptimize(lg.data);
    ++frames;
  }
  for (auto& f : in_flight) f.wait();
  state.counters["fps"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
  state.counters["objects_per_frame"] = double(objects) / double(std::max(1L, frames));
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
BENCHMARK(BM_StereoPipelineFrameParallel)
    ->Arg(2)
    ->ArgName("workers")
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
