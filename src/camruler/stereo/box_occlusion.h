// Occlusion between the detected boxes of one left frame. Where two boxes overlap, the pixels of
// the overlap show the nearer object; matching the farther object on them measures it at its
// occluder's depth. match_boxes_in_right() therefore leaves each box's overlap with nearer boxes
// out of its patches (ncc_matcher.h, kPatches).
//
// Which of two overlapping boxes is nearer: the one whose own disparity, measured outside their
// overlap, is larger by a clear margin; when that is not decided (too little of a box outside
// the overlap, or disparities within the margin), the one whose bottom edge is lower in the
// image, as for objects standing on a ground plane seen from above its horizon (road scenes).
//
//   std::vector<StereoMatch> m = match_boxes_in_right(left_gray, right_gray, boxes, options);
#pragma once

#include "camruler/stereo/ncc_matcher.h"

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::stereo {

enum class DepthOrderCue { kNone, kDisparity, kBottomEdge };

struct BoxOcclusionOptions {
  // Disparities (outside the overlap) must differ by this fraction of the larger one, and at
  // least min_disparity_gap_px, to decide the order.
  double disparity_margin = 0.1;
  double min_disparity_gap_px = 1.0;
  double min_overlap_px = 2.0;  // thinner overlaps are ignored (touching boxes)
  bool use_disparity = true;    // false: the bottom edge alone decides
};

// For box i, the indices of the overlapping boxes in front of it. nearer_than(i, j) for pairs
// that overlap. disparities: each box's disparity outside its overlaps (NaN when unknown).
struct BoxDepthOrder {
  std::vector<std::vector<size_t>> in_front_of;  // per box
  std::vector<std::vector<DepthOrderCue>> cue;   // per box, the cue that put each one in front
};

// The order from the bottom edges and, where given (finite), each box's own disparity.
BoxDepthOrder order_boxes_by_depth(const std::vector<cv::Rect2d>& boxes,
                                   const std::vector<double>& disparities,
                                   const BoxOcclusionOptions& options = {});

// Every box matched in the right image; with kPatches, the overlap with the boxes in front of
// it is left out. With kWholeBox this is match_in_right() per box.
std::vector<StereoMatch> match_boxes_in_right(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                              const std::vector<cv::Rect2d>& boxes_in_left,
                                              const MatchOptions& options = {},
                                              const BoxOcclusionOptions& occlusion = {});

}  // namespace camruler::stereo
