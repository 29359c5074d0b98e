// Disparity accuracy of the NCC matcher on a Middlebury 2014 scene (im0, im1, disp0GT.pfm,
// mask0nocc.png): whole-box templates of kSamplePatchPx at a grid of points every kSampleStepPx,
// non-occluded and textured, matched in the right image and compared with the true disparity.
#pragma once

#include "camruler/stereo/ncc_matcher.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace camruler::eval {

inline constexpr int kSamplePatchPx = 21, kSampleStepPx = 24;

struct MiddleburyScore {
  int points = 0, matched = 0, within_1px = 0, within_half_px = 0;
  std::vector<double> errors;        // |measured - true| of the matched points, px
  std::vector<double> signed_close;  // measured - true of the matches within 1 px
};

// left, right: grey CV_8U; truth: CV_32F of the same size (non-finite or <= 0: unknown); mask:
// CV_8U, 255 where not occluded (empty: everywhere). `match` is used with kWholeBox and a
// band of 1 row.
MiddleburyScore score_middlebury_scene(const cv::Mat& left, const cv::Mat& right,
                                       const cv::Mat& truth, const cv::Mat& mask,
                                       stereo::MatchOptions match);

// The title and column header of `camruler eval stereo --middlebury DIR`, and a scene's row.
std::string middlebury_header_text(const std::string& dir, double min_score);
std::string middlebury_row_text(const std::string& scene, const MiddleburyScore& score);

}  // namespace camruler::eval
