// PaperIllumination: how bright the bare paper would be at every point of the sheet, per colour
// channel, so that objects are found by their ratio to the paper rather than by a global
// threshold. Robust to light gradients, tints and soft glare: a smooth cubic surface is fitted to
// bright block percentiles, ignoring blocks darkened by objects.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <optional>

namespace camruler::measure {

class PaperIllumination {
 public:
  // `rectified`: the sheet warped to a grid with `px_per_mm`, sheet origin at pixel `origin_px`;
  // `paper_mask`: pixels known to be on the sheet.
  static std::optional<PaperIllumination> fit(const cv::Mat& rectified, const cv::Mat& paper_mask,
                                              double px_per_mm, cv::Point2d origin_px);

  // Expected BGR of bare paper at a point of the sheet frame (mm).
  cv::Vec3d at(const cv::Point2d& point_in_sheet) const;
  // Per-pixel expected paper colour (CV_32FC3) for a grid whose pixel (u, v) is at sheet point
  // origin_mm + (u, v) / px_per_mm.
  cv::Mat render(cv::Size size, double px_per_mm, cv::Point2d origin_mm) const;

 private:
  static constexpr int kTerms = 10;  // cubic in x, y
  std::array<std::array<double, kTerms>, 3> coefficients_{};
  double scale_mm_ = 300;  // normalises coordinates for conditioning
};

// "How unlike paper" each pixel is, 0 for bare paper, ~1 for black: max(1 - luma ratio, chroma
// shift), from the image and the expected paper colour (both 3-channel, same size). CV_32F.
cv::Mat paper_difference(const cv::Mat& bgr_u8, const cv::Mat& paper_bgr_f32);
// Only the brightness part, 1 - luma ratio (CV_32F). JPEG keeps luma at full resolution but
// halves chroma, so boundaries are located on luma wherever the object is darker than paper.
cv::Mat paper_luma_difference(const cv::Mat& bgr_u8, const cv::Mat& paper_bgr_f32);
// Only the colour part: the largest channel ratio's departure from the luma ratio (CV_32F).
// Shadows darken paper without changing it, so this tells a coloured object from its shadow.
cv::Mat paper_chroma_difference(const cv::Mat& bgr_u8, const cv::Mat& paper_bgr_f32);

}  // namespace camruler::measure
