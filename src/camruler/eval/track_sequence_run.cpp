#include "camruler/eval/track_sequence_run.h"

#include <chrono>

namespace camruler::eval {

std::vector<track::MotBox> sequence_truth(const synth::TrackSequence& sequence) {
  std::vector<track::MotBox> truth;
  for (int f = 0; f < sequence.frame_count(); ++f)
    for (const synth::TruthBox& t : sequence.frames[size_t(f)].objects)
      truth.push_back({f + 1, t.id, t.box_in_image});
  return truth;
}

std::vector<detect::Detection> to_detections(const std::vector<synth::SimulatedDetection>& sim) {
  std::vector<detect::Detection> out;
  out.reserve(sim.size());
  for (const synth::SimulatedDetection& s : sim) {
    detect::Detection d;
    d.box_in_image = s.box_in_image;
    d.score = s.score;
    d.class_id = 0;
    d.class_name = "object";
    out.push_back(std::move(d));
  }
  return out;
}

SequenceRun run_on_sequence(const synth::TrackSequence& sequence,
                            const std::vector<std::vector<synth::SimulatedDetection>>& detections,
                            const track::TrackerConfig& config, bool render_frames,
                            const track::MotOptions& options) {
  using Clock = std::chrono::steady_clock;
  SequenceRun run;
  std::unique_ptr<track::MultiObjectTracker> tracker = track::make_tracker(config);
  double update_s = 0, render_s = 0;
  const int n = std::min(sequence.frame_count(), int(detections.size()));
  for (int f = 0; f < n; ++f) {
    cv::Mat frame;
    if (render_frames) {
      const auto t0 = Clock::now();
      frame = synth::render_track_frame(sequence, f);
      render_s += std::chrono::duration<double>(Clock::now() - t0).count();
    }
    const std::vector<detect::Detection> dets = to_detections(detections[size_t(f)]);
    const auto t0 = Clock::now();
    const std::vector<track::TrackedObject> objects = tracker->update(dets, frame);
    update_s += std::chrono::duration<double>(Clock::now() - t0).count();
    for (const track::TrackedObject& o : objects)
      run.predictions.push_back({f + 1, o.track_id, o.box_in_image});
  }
  if (n > 0) {
    run.update_ms_per_frame = 1000 * update_s / n;
    run.render_ms_per_frame = 1000 * render_s / n;
  }
  run.report = track::evaluate_mot(sequence_truth(sequence), run.predictions, options);
  return run;
}

}  // namespace camruler::eval
