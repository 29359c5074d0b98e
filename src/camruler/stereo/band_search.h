// Correlation search along a stereo pair's epipolar band, shared by whole-box and patch matching
// (ncc_matcher.h): where a left-image template correlates best (cv::TM_CCOEFF_NORMED) with the
// right image over a disparity range and a few rows, refined to sub-pixel by parabolas, and the
// left-right check that a match leads back to where it came from.
//
//   BandPeak p = find_in_band(left, right, patch, 0, 64, 2, 24);
//   double d = patch.x - p.x_sub;  // when p.ok
#pragma once

#include <opencv2/core.hpp>

#include <string>

namespace camruler::stereo {

// The best correlation of a template in the band, or why there is none.
struct BandPeak {
  bool ok = false;
  std::string reason;
  double score = 0;
  int x_int = 0;     // template top-left in the right image at the integer peak
  double x_sub = 0;  // ... refined
  double y_sub = 0;
  bool at_range_end = false;  // the best score lies on either end of [dmin, dmax]
};

// Correlation scores of templ at top-left x in [x_lo, x_hi], y in [y_lo, y_hi] of `image` (all
// inside it), around the best one: templates larger than coarse_above px are first located on a
// level reduced 2x or 4x over the whole range, then searched at full resolution only around that.
struct ScoreWindow {
  cv::Mat result;  // CV_32F, TM_CCOEFF_NORMED, top-left (x0, y0)
  int x0 = 0, y0 = 0;
};
ScoreWindow search_scores(const cv::Mat& image, const cv::Mat& templ, int x_lo, int x_hi, int y_lo,
                          int y_hi, int coarse_above);

// Best position of left(t) in the right image with x in [t.x - dmax, t.x - dmin], rows t.y +- band.
BandPeak find_in_band(const cv::Mat& left, const cv::Mat& right, const cv::Rect& t, double dmin,
                      double dmax, int band, int coarse_above);

// The left-right check: the right image's patch at x_in_right, searched back along the left
// image's rows over [dmin, dmax], lands within tolerance_px of patch_in_left.
bool back_match_agrees(const cv::Mat& left, const cv::Mat& right, const cv::Rect& patch_in_left,
                       double x_in_right, double dmin, double dmax, int band, double tolerance_px,
                       int coarse_above);

// Sub-pixel offset of a peak from three samples around it (left, centre, right), in (-0.5, 0.5).
double parabolic_peak_offset(double before, double at, double after);

}  // namespace camruler::stereo
