// Finding a left-image object in the right image by normalized cross-correlation (the paper's
// step that replaces a second detector run): the left box's pixels are the template, searched
// along the epipolar band of the right image (rows +-band_px; a rectified pair needs only a few,
// an unrectified one more), accepted when the correlation coefficient (cv::TM_CCOEFF_NORMED)
// reaches min_score (the paper: 0.5), and refined to sub-pixel by a parabola through the peak.
//
// Two disparities are reported: the paper's d = |x_min_left - x_min_right| at the integer peak, and
// the sub-pixel shift of the match, x_left - x_right (positive for a point in front of the rig).
//
// kPatches matches a grid of small patches inside the box instead of the whole box and takes the
// foreground mode of their disparities: a whole-box template is dragged towards the background
// that shows around a car or a person (KITTI), a patch on the object is not.
#pragma once

#include "camruler/stereo/band_search.h"

#include <opencv2/core.hpp>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace camruler::stereo {

enum class MatchMethod { kWholeBox, kPatches };
const char* match_method_name(MatchMethod method);  // "box" or "patches"
std::optional<MatchMethod> parse_match_method(const std::string& name);

struct MatchOptions {
  double min_score = 0.5;  // gate on the correlation coefficient
  int band_px = 3;         // rows searched above and below the box's rows
  // The template is the box grown by this fraction of its size on each side: the object's
  // outline, not only its inside, then carries the match (needed for untextured objects).
  double margin_fraction = 0;
  double min_disparity_px = 0;  // search range of x_left - x_right
  double max_disparity_px = 0;  // 0: up to the box's own x (the whole row to its left)
  MatchMethod method = MatchMethod::kWholeBox;
  // kPatches: a patch_grid x patch_grid grid over the central inner_fraction of the box.
  int patch_grid = 6;
  double inner_fraction = 0.8;
  // A patch flatter than this (grey levels; the whole box's own "no texture" limit) is skipped.
  // Fainter texture than the eye sees still matches: the score gate and the left-right check,
  // not the contrast, decide whether a textured patch carries the match.
  double min_patch_stddev = 1.0;
  // kPatches: when too few patches match (no texture inside the box, or sensor noise in a dim
  // scene that drowns a small patch's texture), the whole box is matched instead, then the whole
  // box on the images smoothed by a Gaussian of this sigma (px; 0: not), which averages the
  // per-pixel noise away and keeps the object's outline. StereoMatch::matched_by says which.
  bool whole_box_fallback = true;
  double fallback_smoothing_sigma = 1.0;
  // kPatches: a patch counts only when its match, searched back in the left image, returns to
  // it within 1 px (the left-right consistency check; rejects ambiguous small patches).
  bool left_right_check = true;
  // kPatches: fit d = a u + c (a vertical plane's disparity) when the patches' disparities
  // spread like a slanted surface's, and report its median over the object (ncc_matcher.cpp).
  bool slanted_surfaces = true;
  double slant_min_spread = 0.6;  // |a| * box width over the cluster's disparity
  // kPatches: the disparity reported is this quantile of the patches in the mode's cluster.
  double foreground_quantile = 0.9;
  // kPatches: search the patches within [0.5 d - 4, 1.6 d + 8] px of the whole box's disparity d
  // (when the whole box matches with a score of at least 0.3) and fall back to the whole range
  // when any patch's best score lies on an end of that range (the background pulled d off, or
  // a slanted object reaches beyond it). false: always the whole range.
  bool patch_range_from_box = true;
  // Templates larger than this (px) are first matched on a reduced pyramid level, then refined
  // at full resolution around the coarse peak (same result on textured objects, much faster).
  int coarse_above_px = 48;
  // kPatches: the same for each patch and its left-right check, which search the whole row.
  // 0 or less: the patches use coarse_above_px too.
  int patch_coarse_above_px = 24;
};

struct StereoMatch {
  bool matched = false;
  std::string reason;       // why not matched
  cv::Rect2d box_in_right;  // the left box moved by the match
  double score = 0;         // correlation coefficient at the peak (kPatches: median)
  double disparity_px = std::numeric_limits<double>::quiet_NaN();        // sub-pixel shift
  double disparity_paper_px = std::numeric_limits<double>::quiet_NaN();  // |x_min_l - x_min_r|
  double row_offset_px = 0;           // vertical shift of the match (near 0 when rectified)
  int patches_used = 0;               // kPatches: patches that passed the gates
  bool patch_range_narrowed = false;  // kPatches: searched around the whole box's disparity only
  // What gave the disparity: "box", "patches", "box (too few patches matched)" or
  // "box on smoothed images (too few patches matched)"; empty when unmatched.
  std::string matched_by;
};

// left_gray and right_gray: CV_8UC1 of the same size; box_in_left in left pixels.
StereoMatch match_in_right(const cv::Mat& left_gray, const cv::Mat& right_gray,
                           const cv::Rect2d& box_in_left, const MatchOptions& options = {});

// kPatches only: hidden_in_left are left-image regions that show nearer objects (their boxes,
// see box_occlusion.h); patches mostly inside them are not matched, so an occluded object is
// measured on what shows of it, not at its occluder's depth.
StereoMatch match_in_right(const cv::Mat& left_gray, const cv::Mat& right_gray,
                           const cv::Rect2d& box_in_left, const MatchOptions& options,
                           const std::vector<cv::Rect2d>& hidden_in_left);

}  // namespace camruler::stereo
