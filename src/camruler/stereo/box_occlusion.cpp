#include "camruler/stereo/box_occlusion.h"

#include <algorithm>
#include <cmath>

namespace camruler::stereo {

namespace {

bool overlap(const cv::Rect2d& a, const cv::Rect2d& b, double min_px) {
  const cv::Rect2d i = a & b;
  return i.width >= min_px && i.height >= min_px;
}

}  // namespace

BoxDepthOrder order_boxes_by_depth(const std::vector<cv::Rect2d>& boxes,
                                   const std::vector<double>& disparities,
                                   const BoxOcclusionOptions& options) {
  BoxDepthOrder order;
  order.in_front_of.resize(boxes.size());
  order.cue.resize(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i)
    for (size_t j = i + 1; j < boxes.size(); ++j) {
      if (!overlap(boxes[i], boxes[j], options.min_overlap_px)) continue;
      bool i_nearer = false;
      DepthOrderCue cue = DepthOrderCue::kNone;
      const double di = i < disparities.size() ? disparities[i] : std::nan("");
      const double dj = j < disparities.size() ? disparities[j] : std::nan("");
      if (options.use_disparity && std::isfinite(di) && std::isfinite(dj)) {
        const double gap =
            std::max(options.min_disparity_gap_px, options.disparity_margin * std::max(di, dj));
        if (std::abs(di - dj) >= gap) {
          i_nearer = di > dj;
          cue = DepthOrderCue::kDisparity;
        }
      }
      if (cue == DepthOrderCue::kNone) {
        const double bi = boxes[i].y + boxes[i].height, bj = boxes[j].y + boxes[j].height;
        if (bi == bj) continue;  // no cue at all: neither hides the other
        i_nearer = bi > bj;
        cue = DepthOrderCue::kBottomEdge;
      }
      const size_t front = i_nearer ? i : j, back = i_nearer ? j : i;
      order.in_front_of[back].push_back(front);
      order.cue[back].push_back(cue);
    }
  return order;
}

std::vector<StereoMatch> match_boxes_in_right(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                              const std::vector<cv::Rect2d>& boxes,
                                              const MatchOptions& options,
                                              const BoxOcclusionOptions& occlusion) {
  std::vector<StereoMatch> out;
  out.reserve(boxes.size());
  if (options.method != MatchMethod::kPatches) {
    for (const cv::Rect2d& b : boxes)
      out.push_back(match_in_right(left_gray, right_gray, b, options));
    return out;
  }
  // Pass 1: each overlapping box on its own, outside all its overlaps: the disparity cue.
  std::vector<std::vector<cv::Rect2d>> overlapping(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i)
    for (size_t j = 0; j < boxes.size(); ++j)
      if (i != j && overlap(boxes[i], boxes[j], occlusion.min_overlap_px))
        overlapping[i].push_back(boxes[j]);
  std::vector<double> own(boxes.size(), std::nan(""));
  std::vector<StereoMatch> alone(boxes.size());
  if (occlusion.use_disparity)
    for (size_t i = 0; i < boxes.size(); ++i) {
      if (overlapping[i].empty()) continue;
      alone[i] = match_in_right(left_gray, right_gray, boxes[i], options, overlapping[i]);
      if (alone[i].matched) own[i] = alone[i].disparity_px;
    }
  // Pass 2: each box without the overlap of the boxes in front of it.
  const BoxDepthOrder order = order_boxes_by_depth(boxes, own, occlusion);
  for (size_t i = 0; i < boxes.size(); ++i) {
    std::vector<cv::Rect2d> hidden;
    for (size_t f : order.in_front_of[i]) hidden.push_back(boxes[f]);
    if (hidden.size() == overlapping[i].size() && !overlapping[i].empty() &&
        occlusion.use_disparity)
      out.push_back(alone[i]);  // the same region as pass 1
    else
      out.push_back(match_in_right(left_gray, right_gray, boxes[i], options, hidden));
  }
  return out;
}

}  // namespace camruler::stereo
