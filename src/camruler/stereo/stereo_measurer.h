// One stereo frame: every left-image object is matched in the right image (ncc_matcher.h; with
// kPatches the overlaps with nearer boxes left out, box_occlusion.h) and its
// disparity turned into distance, width and height (distance_model.h). An object that is not
// matched keeps its reason and gets no estimate, never a made-up distance.
//
//   std::vector<StereoObject> objects =
//       measure_objects(left_gray, right_gray, boxes, DistanceModel::pinhole(f, B), {});
#pragma once

#include "camruler/detect/detector.h"
#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/ncc_matcher.h"

#include <optional>
#include <vector>

namespace camruler::stereo {

// A left-image object with the id its tracker (or the supplied boxes) gave it.
struct LeftObject {
  int id = -1;
  detect::Detection detection;
};

enum class DisparityKind { kSubpixel, kPaper };  // which disparity feeds the model

struct StereoMeasureOptions {
  MatchOptions match;
  DisparityKind disparity = DisparityKind::kSubpixel;
};

struct StereoObject {
  int id = -1;
  detect::Detection detection;           // the left box
  StereoMatch match;                     // the right box, score, both disparities or why unmatched
  std::optional<SizeEstimate> estimate;  // nullopt when unmatched or the model has no answer
};

std::vector<StereoObject> measure_objects(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                          const std::vector<LeftObject>& objects,
                                          const DistanceModel& model,
                                          const StereoMeasureOptions& options = {});

}  // namespace camruler::stereo
