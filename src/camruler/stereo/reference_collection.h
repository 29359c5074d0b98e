// `stereo collect`'s measurement of the reference object: per frame, the largest candidate box
// matched in the right image; then the frames averaged into one sample per known distance (the
// frames split in order into one equal group per distance; unmatched frames left out).
#pragma once

#include "camruler/stereo/disparity_kind.h"
#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/ncc_matcher.h"

#include <opencv2/core.hpp>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace camruler::stereo {

struct ReferenceFrame {
  bool matched = false;
  std::string reason;  // why not: no candidate box, or the match's reason
  double disparity_px = std::numeric_limits<double>::quiet_NaN();
  double disparity_paper_px = 0, box_width_px = 0, box_height_px = 0, match_score = 0;
};

// The largest of `candidates` (left boxes) matched in the right image (grey, CV_8UC1).
ReferenceFrame measure_reference_frame(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                       const std::vector<cv::Rect2d>& candidates,
                                       const MatchOptions& match);

// One averaged sample per distance, with the paper disparity and score beside it.
struct ReferenceRecord {
  ReferenceSample sample;  // disparity of the chosen kind
  double disparity_paper_px = 0, match_score = 0;
};

// nullopt when there are no frames or their count is not a multiple of distances_mm.size();
// a distance whose frames all failed has no record.
std::optional<std::vector<ReferenceRecord>> average_reference_frames(
    const std::vector<ReferenceFrame>& frames, const std::vector<double>& distances_mm,
    double object_width_mm, double object_height_mm, DisparityKind disparity);

}  // namespace camruler::stereo
