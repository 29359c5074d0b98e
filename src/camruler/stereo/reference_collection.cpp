#include "camruler/stereo/reference_collection.h"

#include <algorithm>

namespace camruler::stereo {

ReferenceFrame measure_reference_frame(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                       const std::vector<cv::Rect2d>& candidates,
                                       const MatchOptions& match) {
  ReferenceFrame frame;
  if (candidates.empty()) {
    frame.reason = "no reference object box";
    return frame;
  }
  const cv::Rect2d box = *std::max_element(
      candidates.begin(), candidates.end(),
      [](const cv::Rect2d& a, const cv::Rect2d& b) { return a.area() < b.area(); });
  const StereoMatch m = match_in_right(left_gray, right_gray, box, match);
  if (!m.matched) {
    frame.reason = "unmatched (" + m.reason + ")";
    return frame;
  }
  frame.matched = true;
  frame.disparity_px = m.disparity_px;
  frame.disparity_paper_px = m.disparity_paper_px;
  frame.box_width_px = box.width;
  frame.box_height_px = box.height;
  frame.match_score = m.score;
  return frame;
}

std::optional<std::vector<ReferenceRecord>> average_reference_frames(
    const std::vector<ReferenceFrame>& frames, const std::vector<double>& distances_mm,
    double object_width_mm, double object_height_mm, DisparityKind disparity) {
  if (frames.empty() || distances_mm.empty() || frames.size() % distances_mm.size())
    return std::nullopt;
  const size_t group = frames.size() / distances_mm.size();
  std::vector<ReferenceRecord> records;
  for (size_t g = 0; g < distances_mm.size(); ++g) {
    ReferenceFrame sum;
    sum.disparity_px = 0;
    int n = 0;
    for (size_t i = g * group; i < (g + 1) * group; ++i) {
      if (!frames[i].matched) continue;
      sum.disparity_px += frames[i].disparity_px;
      sum.disparity_paper_px += frames[i].disparity_paper_px;
      sum.box_width_px += frames[i].box_width_px;
      sum.box_height_px += frames[i].box_height_px;
      sum.match_score += frames[i].match_score;
      ++n;
    }
    if (n == 0) continue;
    ReferenceRecord r;
    r.sample.distance_mm = distances_mm[g];
    r.sample.disparity_px =
        disparity == DisparityKind::kPaper ? sum.disparity_paper_px / n : sum.disparity_px / n;
    r.sample.box_width_px = sum.box_width_px / n;
    r.sample.box_height_px = sum.box_height_px / n;
    r.sample.object_width_mm = object_width_mm;
    r.sample.object_height_mm = object_height_mm;
    r.disparity_paper_px = sum.disparity_paper_px / n;
    r.match_score = sum.match_score / n;
    records.push_back(r);
  }
  return records;
}

}  // namespace camruler::stereo
