#include "camruler/eval/stereo_middlebury_score.h"

#include "camruler/eval/stereo_statistics.h"

#include <algorithm>
#include <cmath>

namespace camruler::eval {

MiddleburyScore score_middlebury_scene(const cv::Mat& left, const cv::Mat& right,
                                       const cv::Mat& truth, const cv::Mat& mask,
                                       stereo::MatchOptions match) {
  match.method = stereo::MatchMethod::kWholeBox;
  match.band_px = 1;  // rectified to a fraction of a pixel
  MiddleburyScore s;
  constexpr int kPatch = kSamplePatchPx;
  for (int y = kPatch; y + kPatch < left.rows; y += kSampleStepPx)
    for (int x = kPatch; x + kPatch < left.cols; x += kSampleStepPx) {
      const float d = truth.at<float>(y, x);
      if (!std::isfinite(d) || d <= 0) continue;
      if (!mask.empty() && mask.at<uchar>(y, x) != 255) continue;
      const cv::Rect2d box(x - kPatch / 2, y - kPatch / 2, kPatch, kPatch);
      cv::Scalar mean, sd;
      cv::meanStdDev(left(cv::Rect(box)), mean, sd);
      if (sd[0] < 4) continue;  // flat: no texture to match
      ++s.points;
      const stereo::StereoMatch m = stereo::match_in_right(left, right, box, match);
      if (!m.matched) continue;
      ++s.matched;
      const double err = std::abs(m.disparity_px - d);
      s.errors.push_back(err);
      if (err <= 1) s.signed_close.push_back(m.disparity_px - d);
      s.within_1px += err <= 1;
      s.within_half_px += err <= 0.5;
    }
  return s;
}

std::string middlebury_header_text(const std::string& dir, double min_score) {
  return "Middlebury (" + dir + "): NCC disparity at sample points (" +
         formatted("%dx%d px templates every %d px", kSamplePatchPx, kSamplePatchPx,
                   kSampleStepPx) +
         ", non-occluded, textured), gate " + fixed_decimals(min_score, 2) + "\n" +
         "scene          points matched  mean |err| px  median px  within 1 px  within 0.5 px  "
         "signed median px (within 1 px)\n";
}

std::string middlebury_row_text(const std::string& scene, const MiddleburyScore& s) {
  double mean_err = 0;
  for (double e : s.errors) mean_err += e;
  mean_err = s.errors.empty() ? std::nan("") : mean_err / double(s.errors.size());
  return scene + std::string(std::max<size_t>(1, 15 - scene.size()), ' ') +
         std::to_string(s.points) + "    " + std::to_string(s.matched) + "      " +
         fixed_decimals(mean_err, 2) + "           " + fixed_decimals(median_of(s.errors), 2) +
         "       " + fixed_decimals(100.0 * s.within_1px / std::max(1, s.matched), 1) + "%       " +
         fixed_decimals(100.0 * s.within_half_px / std::max(1, s.matched), 1) + "%         " +
         fixed_decimals(median_of(s.signed_close), 3) + "\n";
}

}  // namespace camruler::eval
