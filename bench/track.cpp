// Tracker speed: one update for 50 objects (ByteTrack, BoT-SORT without frames), camera-motion
// compensation on 640x480 frames, and the assignment solver. Targets (issue 4): update <= 1 ms
// per frame for 50 objects, compensation <= 5 ms per 640x480 frame. Each benchmark also reports
// the MOTA of what it ran, so that speed is never bought with accuracy.
#include "camruler/eval/track_sequence_run.h"
#include "camruler/synth/track_sequence.h"
#include "camruler/track/camera_motion.h"
#include "camruler/track/linear_assignment.h"

#include <benchmark/benchmark.h>

#include <random>

namespace {

using namespace camruler;

struct Workload {
  synth::TrackSequence sequence;
  std::vector<std::vector<detect::Detection>> detections;
  std::vector<std::vector<synth::SimulatedDetection>> simulated;
};

const Workload& fifty_objects() {
  static const Workload w = [] {
    Workload w;
    synth::TrackSequenceOptions options;
    options.objects = 50;
    options.min_size_px = 16;
    options.max_size_px = 32;
    options.frames = 200;
    w.sequence = synth::make_track_sequence(options, 50);
    w.simulated = synth::sequence_detections(w.sequence, synth::DetectionNoise::noisy(), 1);
    for (const auto& f : w.simulated) w.detections.push_back(eval::to_detections(f));
    return w;
  }();
  return w;
}

void tracker_update(benchmark::State& state, track::TrackerConfig config) {
  const Workload& w = fifty_objects();
  config.gmc_method = track::GmcMethod::kNone;  // association and Kalman only
  auto tracker = track::make_tracker(config);
  size_t f = 0, boxes = 0;
  for (auto _ : state) {
    if (f == w.detections.size()) {
      f = 0;
      tracker->reset();
    }
    boxes += w.detections[f].size();
    benchmark::DoNotOptimize(tracker->update(w.detections[f++], cv::Mat()));
  }
  state.counters["detections_per_frame"] = double(boxes) / double(state.iterations());
  state.counters["MOTA"] =
      eval::run_on_sequence(w.sequence, w.simulated, config, false).report.mota;
}

void BM_ByteTrackUpdate50Objects(benchmark::State& state) {
  tracker_update(state, track::TrackerConfig::bytetrack());
}
BENCHMARK(BM_ByteTrackUpdate50Objects)->Unit(benchmark::kMillisecond);

void BM_BotSortUpdate50ObjectsNoFrames(benchmark::State& state) {
  tracker_update(state, track::TrackerConfig::botsort());
}
BENCHMARK(BM_BotSortUpdate50ObjectsNoFrames)->Unit(benchmark::kMillisecond);

void BM_CameraMotion640x480(benchmark::State& state) {
  // Arg 1: OpenCV single-threaded, so that CPU time is all the work even on a loaded machine.
  const int threads_before = cv::getNumThreads();
  if (state.range(0) == 1) cv::setNumThreads(1);
  synth::TrackSequenceOptions options;
  options.frames = 30;
  const synth::TrackSequence seq = synth::make_track_sequence(options, 9);
  std::vector<cv::Mat> frames;
  for (int f = 0; f < seq.frame_count(); ++f) frames.push_back(synth::render_track_frame(seq, f));
  track::CameraMotionEstimator cmc;
  size_t f = 0;
  double error = 0;
  int64_t estimated = 0;
  for (auto _ : state) {
    const size_t i = f++ % frames.size();
    if (i == 0) cmc.reset();
    const track::CameraMotionReport r = cmc.apply(frames[i]);
    if (r.estimated) {
      const cv::Point2d d = seq.frames[i].camera_offset - seq.frames[i - 1].camera_offset;
      error += std::hypot(r.current_from_previous(0, 2) + d.x, r.current_from_previous(1, 2) + d.y);
      ++estimated;
    }
  }
  state.counters["mean_error_px"] = estimated ? error / double(estimated) : 0;
  cv::setNumThreads(threads_before);
}
BENCHMARK(BM_CameraMotion640x480)
    ->ArgName("single_thread")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

void BM_GatedAssignment(benchmark::State& state) {
  const int n = int(state.range(0));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  track::CostMatrix c(n, n);
  for (double& v : c.values) v = u(rng) < 0.1 ? u(rng) * 0.5 : 1.0;  // sparse overlaps, like IoU
  for (auto _ : state) benchmark::DoNotOptimize(track::linear_assignment(c, 0.8));
}
BENCHMARK(BM_GatedAssignment)->Arg(10)->Arg(50)->Arg(200)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
