// Greedy non-maximum suppression as Ultralytics runs it (torchvision.ops.nms on boxes offset by
// class so that classes never suppress each other).
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::detect {

struct Candidate {
  cv::Rect2d box;  // x, y, width, height in the frame the caller chose (input or image pixels)
  float score = 0;
  int class_id = 0;
};

// Intersection over union of two boxes; 0 when either is empty.
double box_iou(const cv::Rect2d& a, const cv::Rect2d& b);

struct NmsOptions {
  float iou_threshold = 0.7f;  // a box overlapping a kept higher-scored one by more is suppressed
  bool agnostic = false;       // true: boxes of different classes suppress each other too
  int max_keep = 300;          // at most this many results
  int max_candidates =
      30000;  // only the best this many candidates enter NMS (Ultralytics' max_nms)
};

// Indices into candidates of the boxes kept, by descending score (ties keep input order).
std::vector<int> nms(const std::vector<Candidate>& candidates, const NmsOptions& options);

}  // namespace camruler::detect
