// What `StereoPipeline` (stereo_pipeline.h) does with each frame pair, validated once before the
// first frame: where the left objects come from (supplied boxes or a YOLO detector), tracking,
// the calibration and rectification, the matching and the distance model, smoothing.
#pragma once

#include "camruler/core/status.h"
#include "camruler/stereo/disparity_kind.h"
#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/ncc_matcher.h"
#include "camruler/stereo/stereo_calibration.h"
#include "camruler/stereo/stereo_object.h"

#include <map>
#include <optional>
#include <string>
#include <variant>

namespace camruler::stereo {

// Left objects given per frame (a detector's output read from a file, or a test's boxes).
struct SuppliedObjects {
  // Frame number (from 1) -> its objects. When any object of a frame has no id (-1), the tracker
  // gives the frame's objects their ids, or, without a tracker, their index + 1.
  std::map<int, std::vector<LeftObject>> by_frame;
};

// Left objects from a YOLO ONNX detector, made at the first frame when its size is known.
struct DetectorObjects {
  std::string model_path;
  int input_size = 480;          // the network input's longer side, px
  bool square = false;           // input_size x input_size; false: the frames' aspect
  float conf_threshold = 0.25f;  // detector confidence gate
};

using ObjectSource = std::variant<SuppliedObjects, DetectorObjects>;

// The library's one error shape (core/status.h): kInvalidOptions (the options contradict
// themselves or are out of range), kBadInput (the calibration does not fit the frames, or lacks
// the extrinsics), kModelUnavailable (the detector's model cannot be loaded).
using PipelineStatus = Status;
using PipelineError = Error;

struct StereoPipelineOptions {
  ObjectSource objects;
  // With a detector: run it every N frames (>= 1); the tracker's Kalman velocity carries the
  // boxes in between.
  int detect_every = 1;
  // With a detector: frames detected at once (1 to 16), one single-threaded network each, so
  // results come out that many detection frames late; 1: one frame at a time on all cores.
  int detect_workers = 2;
  std::string tracker = "botsort";  // a builtin tracker (track/tracker_config.h) or "none"
  std::optional<StereoCalibration> calibration;  // needs the extrinsics R and T
  bool rectify = true;                           // with a calibration: undistort and rectify
  // nullopt: pinhole from the calibration (the rectified focal length when rectifying).
  std::optional<DistanceModel> model;
  MatchOptions match;  // its band_px is replaced by band_px below
  // Rows searched above and below; negative: 3 when rectified or without a calibration, else 5%
  // of the frame height (at least 3), for the unrectified rows of a calibrated rig.
  int band_px = -1;
  DisparityKind disparity = DisparityKind::kSubpixel;
  int smooth_window = 0;  // > 0: each id's median over its last N frames (StereoObject::smoothed)
  // Each matched object's 3D extent from the dense disparity in its box (StereoObject::extent).
  bool measure_extent = true;

  // nullopt when the options are usable; else kInvalidOptions or kBadInput and why.
  std::optional<PipelineError> validate() const;
};

}  // namespace camruler::stereo
