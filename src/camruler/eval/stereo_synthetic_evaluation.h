// The paper's experiment on generated stereo scenes with exact truth: a reference object of known
// size is recorded at 50, 65, ..., 200 cm (what `stereo collect` does with a real rig), the
// linear and mlp models are fitted on it, and test objects of other sizes, at other places in the
// image, at 50 to 200 cm are measured with each model, with the rig calibrated (rectified with
// its exact calibration) or uncalibrated (raw frames of a rig with a small relative rotation and
// lens distortion; pinhole then uses the nominal focal length and baseline).
//
// Scenes: the rig looks straight down at a textured table; objects are thin rectangles lying on
// it, so an object's distance is the camera height minus its thickness and its width and height
// are the rectangle's sides. Detections are the objects' exact bounding boxes (in rectified
// coordinates when calibrated), so the figures measure the stereo part alone.
#pragma once

#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/ncc_matcher.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace camruler::eval {

struct SyntheticStereoOptions {
  int width = 640, height = 480;
  double focal_px = 550;    // about a Logitech C270's 60 degree field of view at 640x480
  double baseline_mm = 75;  // the paper's rig
  bool calibrated = true;
  // The uncalibrated rig (also the calibrated one's true geometry, which calibration removes).
  cv::Vec3d right_rotation_rad{0.002, 0.006, 0.003};
  cv::Vec<double, 5> distortion{-0.06, 0.02, 0, 0, 0};
  std::vector<double> reference_distances_mm;  // empty: 500, 650, ..., 2000
  double reference_width_mm = 200, reference_height_mm = 150;
  std::vector<double> test_distances_mm;  // empty: 500, 600, ..., 2000
  stereo::MatchOptions match;             // band widened automatically when uncalibrated
  stereo::FitOptions fit;
  uint64_t seed = 1;
};

struct SyntheticObjectResult {
  double distance_mm = 0, width_mm = 0, height_mm = 0;  // truth
  bool matched = false;
  std::string reason;
  double disparity_px = 0;
  std::array<std::optional<stereo::SizeEstimate>, 3> estimates;  // pinhole, linear, mlp
};

struct SyntheticStereoReport {
  bool ok = false;
  std::string reason;
  std::vector<stereo::ReferenceSample> reference;
  stereo::FitReport linear, mlp;
  stereo::DistanceModel pinhole;
  std::vector<SyntheticObjectResult> objects;
};

SyntheticStereoReport evaluate_synthetic_stereo(const SyntheticStereoOptions& options);

}  // namespace camruler::eval
