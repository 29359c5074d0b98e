// Association costs between track boxes and detection boxes (Ultralytics' matching.py).
#pragma once

#include "camruler/track/linear_assignment.h"

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::track {

// Intersection over union of two boxes; 0 when either has no area.
double box_iou(const cv::Rect2d& a, const cv::Rect2d& b);

// 1 - IoU for every (track, detection) pair: rows = tracks, cols = detections.
CostMatrix iou_distance(const std::vector<cv::Rect2d>& track_boxes,
                        const std::vector<cv::Rect2d>& detection_boxes);

// ByteTrack's fuse_score: cost' = 1 - (1 - cost) * score of the detection (column), so a weak
// detection needs more overlap to match.
void fuse_score(CostMatrix& cost, const std::vector<float>& detection_scores);

}  // namespace camruler::track
