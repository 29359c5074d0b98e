// The objects of one stereo frame and what was measured of them (StereoPipeline's output): every
// left-image object with its match in the right image (match_boxes_in_right, box_occlusion.h)
// and the distance, width and height its disparity gives (distance_model.h). An object that is
// not matched keeps its reason and gets no estimate, never a made-up distance.
//
//   std::vector<StereoObject> objects = estimate_objects(
//       left_objects, match_boxes_in_right(left_gray, right_gray, boxes, match), model, kind);
#pragma once

#include "camruler/detect/detector.h"
#include "camruler/stereo/disparity_kind.h"
#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/ncc_matcher.h"
#include "camruler/stereo/object_extent.h"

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
  // The 3D extent from the disparity inside the box (object_extent.h): the fitted box and the
  // points' distance, beside the box-times-Z/f estimate; nullopt when unmatched or not measured.
  std::optional<ObjectExtent> extent;
};

// Pairs objects[i] with matches[i] (same size) and the model's estimate from its disparity.
std::vector<StereoObject> estimate_objects(const std::vector<LeftObject>& objects,
                                           const std::vector<StereoMatch>& matches,
                                           const DistanceModel& model, DisparityKind disparity);

}  // namespace camruler::stereo
