// The objects of one stereo frame and what was measured of them: every left-image object is
// matched in the right image (with kPatches the overlaps with nearer boxes left out,
// box_occlusion.h) and its disparity turned into distance, width and height (distance_model.h).
// An object that is not matched keeps its reason and gets no estimate, never a made-up distance.
//
//   std::vector<StereoObject> objects =
//       measure_objects(left_gray, right_gray, boxes, DistanceModel::pinhole(f, B), match, {});
#pragma once

#include "camruler/detect/detector.h"
#include "camruler/stereo/disparity_kind.h"
#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/ncc_matcher.h"

#include <optional>
#include <vector>

namespace camruler::stereo {

// A left-image object with the id its tracker (or the supplied boxes) gave it; -1: none.
struct LeftObject {
  int id = -1;
  detect::Detection detection;
};

struct StereoObject {
  int id = -1;
  detect::Detection detection;           // the left box
  StereoMatch match;                     // the right box, score, both disparities or why unmatched
  std::optional<SizeEstimate> estimate;  // nullopt when unmatched or the model has no answer
  // The id's median distance, width and height over its last frames (StereoPipeline's
  // smooth_window); nullopt when smoothing is off, the object has no id or no estimate.
  std::optional<SizeEstimate> smoothed;
};

// Pairs objects[i] with matches[i] (same size) and the model's estimate from its disparity.
std::vector<StereoObject> estimate_objects(const std::vector<LeftObject>& objects,
                                           const std::vector<StereoMatch>& matches,
                                           const DistanceModel& model, DisparityKind disparity);

// Matches all objects of a frame together (match_boxes_in_right), then estimate_objects().
// left_gray and right_gray: CV_8UC1 of the same size.
std::vector<StereoObject> measure_objects(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                          const std::vector<LeftObject>& objects,
                                          const DistanceModel& model, const MatchOptions& match,
                                          DisparityKind disparity = DisparityKind::kSubpixel);

}  // namespace camruler::stereo
