#include "camruler/detect/nms.h"

#include <algorithm>
#include <numeric>

namespace camruler::detect {

double box_iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  if (a.width <= 0 || a.height <= 0 || b.width <= 0 || b.height <= 0) return 0;
  const double ix = std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x);
  const double iy = std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y);
  if (ix <= 0 || iy <= 0) return 0;
  const double inter = ix * iy;
  return inter / (a.area() + b.area() - inter);
}

std::vector<int> nms(const std::vector<Candidate>& candidates, const NmsOptions& options) {
  std::vector<int> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return candidates[a].score > candidates[b].score; });
  if (int(order.size()) > options.max_candidates) order.resize(std::max(0, options.max_candidates));
  std::vector<int> kept;
  std::vector<char> suppressed(order.size(), 0);
  for (std::size_t i = 0; i < order.size() && int(kept.size()) < options.max_keep; ++i) {
    if (suppressed[i]) continue;
    const Candidate& best = candidates[order[i]];
    kept.push_back(order[i]);
    for (std::size_t j = i + 1; j < order.size(); ++j) {
      if (suppressed[j]) continue;
      const Candidate& other = candidates[order[j]];
      if (!options.agnostic && other.class_id != best.class_id) continue;
      if (box_iou(best.box, other.box) > options.iou_threshold) suppressed[j] = 1;
    }
  }
  return kept;
}

}  // namespace camruler::detect
