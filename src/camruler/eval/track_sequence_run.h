// Runs a tracker over a generated sequence (synth/track_sequence.h) and scores it against the
// sequence's ground truth: the evaluation behind `camruler eval track --synthetic`, the tests and
// the benchmark.
#pragma once

#include "camruler/synth/track_sequence.h"
#include "camruler/track/mot_metrics.h"
#include "camruler/track/tracker.h"

#include <vector>

namespace camruler::eval {

struct SequenceRun {
  std::vector<track::MotBox> predictions;  // 1-based frames
  track::MotReport report;
  double update_ms_per_frame = 0;  // tracker update including camera-motion compensation
  double render_ms_per_frame = 0;  // frame synthesis (0 when frames are not rendered)
};

// Ground truth of the sequence as MOT boxes (1-based frames).
std::vector<track::MotBox> sequence_truth(const synth::TrackSequence& sequence);

// Detections of the simulated detector as detect::Detection (class 0 "object").
std::vector<detect::Detection> to_detections(const std::vector<synth::SimulatedDetection>& d);

// render_frames: give the tracker the rendered frames (needed by BoT-SORT's compensation).
SequenceRun run_on_sequence(const synth::TrackSequence& sequence,
                            const std::vector<std::vector<synth::SimulatedDetection>>& detections,
                            const track::TrackerConfig& config, bool render_frames,
                            const track::MotOptions& options = {});

}  // namespace camruler::eval
