// The stereo measurement of a frame sequence, the paper's system as one library type: per frame
// pair, optional undistortion and rectification, left objects (supplied, or a YOLO detector on
// the left frame, every N frames, several frames in flight), track ids, NCC matching in the right
// frame with occlusion between the boxes, distance, width and height from the distance model,
// and each id's smoothed values.
//
//   auto made = StereoPipeline::create(options);           // options validated once
//   auto& pipeline = std::get<StereoPipeline>(made);        // or a PipelineError
//   for (each pair) {
//     if (auto error = pipeline.push(left, right)) ...      // only the first frame can fail
//     while (auto frame = pipeline.next_ready()) emit(*frame);
//   }
//   pipeline.finish();
//   while (auto frame = pipeline.next_ready()) emit(*frame);
//
// With detect_workers > 1 the detectors work ahead of the frame being measured: a frame's result
// is ready once detect_workers x detect_every later frames were pushed (or after finish()).
// Frames come out in the order pushed; the same input gives the same objects.
#pragma once

#include "camruler/stereo/stereo_object.h"
#include "camruler/stereo/stereo_pipeline_options.h"

#include <opencv2/core.hpp>

#include <memory>
#include <optional>
#include <variant>
#include <vector>

namespace camruler::stereo {

// Time spent per stage over all frames measured so far, ms. "detect" is the wait for the
// detector's result when detectors work ahead.
struct StereoStageTimes {
  double rectify_ms = 0, detect_ms = 0, track_ms = 0, match_ms = 0, model_ms = 0;
  double extent_ms = 0;  // dense disparity and 3D boxes
};

struct StereoFrame {
  long frame = 0;  // from 1, in the order pushed
  cv::Mat left;    // the left frame measured (BGR; rectified when rectifying), for drawing
  std::vector<StereoObject> objects;  // every object of the frame, matched or with its reason
};

class StereoPipeline {
 public:
  // A pipeline, or kInvalidOptions / kBadInput from options.validate().
  static std::variant<StereoPipeline, PipelineError> create(StereoPipelineOptions options);
  StereoPipeline(StereoPipeline&&) noexcept;
  StereoPipeline& operator=(StereoPipeline&&) noexcept;
  ~StereoPipeline();

  // The next pair as read (BGR, both of one size; the pixels are shared, not copied). The first
  // pair sets up what its size decides: kBadInput when the calibration is for another size,
  // kModelUnavailable when the detector cannot be made; then nothing was queued.
  std::optional<PipelineError> push(const cv::Mat& left_bgr, const cv::Mat& right_bgr);
  // No more pairs: next_ready() then gives every frame still queued.
  void finish();
  // The next frame measured, when its detections are due; nullopt otherwise.
  std::optional<StereoFrame> next_ready();

  const StereoStageTimes& total_times() const;
  long frames_measured() const;

 private:
  struct Impl;
  explicit StereoPipeline(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace camruler::stereo
