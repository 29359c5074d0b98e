#include "camruler/track/box_cost.h"

#include <algorithm>

namespace camruler::track {

double box_iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double ix = std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x);
  const double iy = std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y);
  if (ix <= 0 || iy <= 0) return 0;
  const double inter = ix * iy;
  const double uni = a.width * a.height + b.width * b.height - inter;
  return uni > 0 ? inter / uni : 0;
}

CostMatrix iou_distance(const std::vector<cv::Rect2d>& tracks,
                        const std::vector<cv::Rect2d>& detections) {
  CostMatrix cost(int(tracks.size()), int(detections.size()), 1.0);
  for (size_t t = 0; t < tracks.size(); ++t)
    for (size_t d = 0; d < detections.size(); ++d)
      cost(int(t), int(d)) = 1.0 - box_iou(tracks[t], detections[d]);
  return cost;
}

void fuse_score(CostMatrix& cost, const std::vector<float>& scores) {
  for (int r = 0; r < cost.rows; ++r)
    for (int c = 0; c < cost.cols; ++c) cost(r, c) = 1.0 - (1.0 - cost(r, c)) * scores[c];
}

}  // namespace camruler::track
