#include "camruler/stereo/band_search.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler::stereo {

double parabolic_peak_offset(double before, double at, double after) {
  const double denominator = before - 2 * at + after;
  if (!(denominator < 0)) return 0;  // not a maximum (flat or NaN): no refinement
  return std::clamp(0.5 * (before - after) / denominator, -0.5, 0.5);
}

ScoreWindow search_scores(const cv::Mat& image, const cv::Mat& templ, int x_lo, int x_hi, int y_lo,
                          int y_hi, int coarse_above) {
  int sx_lo = x_lo, sx_hi = x_hi, sy_lo = y_lo, sy_hi = y_hi;
  const int largest = std::max(templ.cols, templ.rows);
  if (largest > coarse_above && x_hi - x_lo > 16) {
    const int k = largest > 4 * coarse_above ? 4 : 2;
    cv::Mat small_t, small_s;
    cv::resize(templ, small_t, cv::Size(), 1.0 / k, 1.0 / k, cv::INTER_AREA);
    const cv::Rect strip(x_lo, y_lo, x_hi - x_lo + templ.cols, y_hi - y_lo + templ.rows);
    cv::resize(image(strip), small_s, cv::Size(), 1.0 / k, 1.0 / k, cv::INTER_AREA);
    if (small_s.cols >= small_t.cols && small_s.rows >= small_t.rows && small_t.cols >= 4 &&
        small_t.rows >= 4) {
      cv::Mat coarse;
      cv::matchTemplate(small_s, small_t, coarse, cv::TM_CCOEFF_NORMED);
      cv::Point at;
      cv::minMaxLoc(coarse, nullptr, nullptr, nullptr, &at);
      const int cx = x_lo + at.x * k, cy = y_lo + at.y * k;
      sx_lo = std::max(x_lo, cx - k - 2);
      sx_hi = std::min(x_hi, cx + k + 2);
      sy_lo = std::max(y_lo, cy - k - 1);
      sy_hi = std::min(y_hi, cy + k + 1);
    }
  }
  ScoreWindow w;
  w.x0 = sx_lo;
  w.y0 = sy_lo;
  const cv::Rect strip(sx_lo, sy_lo, sx_hi - sx_lo + templ.cols, sy_hi - sy_lo + templ.rows);
  cv::matchTemplate(image(strip), templ, w.result, cv::TM_CCOEFF_NORMED);
  return w;
}

BandPeak find_in_band(const cv::Mat& left, const cv::Mat& right, const cv::Rect& t, double dmin,
                      double dmax, int band, int coarse_above) {
  BandPeak peak;
  const int x_lo = t.x - int(std::ceil(dmax)), x_hi = t.x - int(std::floor(dmin));
  const int x_lo_c = std::max(0, x_lo), x_hi_c = std::min(right.cols - t.width, x_hi);
  if (x_hi_c < x_lo_c) {
    peak.reason = "the object leaves the right image";
    return peak;
  }
  const int y_lo = std::max(0, t.y - band), y_hi = std::min(right.rows - t.height, t.y + band);
  if (y_hi < y_lo) {
    peak.reason = "the box is outside the right image";
    return peak;
  }
  const ScoreWindow w = search_scores(right, left(t), x_lo_c, x_hi_c, y_lo, y_hi, coarse_above);
  const cv::Mat& result = w.result;
  double best = 0;
  cv::Point at;
  cv::minMaxLoc(result, nullptr, &best, nullptr, &at);
  if (!std::isfinite(best)) {
    peak.reason = "the correlation is undefined (flat image)";
    return peak;
  }
  peak.score = best;
  peak.x_int = w.x0 + at.x;
  const int y_int = w.y0 + at.y;
  // A peak on the search range's large-disparity end: the true match may lie beyond it.
  if (peak.x_int == x_lo_c && (x_lo_c > x_lo || x_lo_c == 0)) {
    peak.reason = "the object leaves the right image";
    return peak;
  }
  if (peak.x_int == x_lo && dmax > dmin) {
    peak.reason = "the disparity is at the end of the search range";
    peak.at_range_end = true;
    return peak;
  }
  peak.at_range_end = peak.x_int == x_hi && dmax > dmin;
  const float* row = result.ptr<float>(at.y);
  double dx = 0, dy = 0;
  if (at.x > 0 && at.x + 1 < result.cols)
    dx = parabolic_peak_offset(row[at.x - 1], row[at.x], row[at.x + 1]);
  if (at.y > 0 && at.y + 1 < result.rows)
    dy = parabolic_peak_offset(result.at<float>(at.y - 1, at.x), row[at.x],
                               result.at<float>(at.y + 1, at.x));
  peak.x_sub = peak.x_int + dx;
  peak.y_sub = y_int + dy;
  peak.ok = true;
  return peak;
}

// The left-right check: the right image's patch at its match, searched back along the left
// image's rows over the same disparities, must land where it came from (within tolerance_px).
// A small patch can correlate well with some other stretch of the row; that match rarely
// correlates best back with its origin.
bool back_match_agrees(const cv::Mat& left, const cv::Mat& right, const cv::Rect& patch_in_left,
                       double x_in_right, double dmin, double dmax, int band, double tolerance_px,
                       int coarse_above) {
  const int xr = int(std::lround(x_in_right));
  const int yr = patch_in_left.y;
  const cv::Rect r(xr, yr, patch_in_left.width, patch_in_left.height);
  if ((r & cv::Rect(0, 0, right.cols, right.rows)) != r) return false;
  const int x_lo = std::max(0, xr + int(std::floor(dmin)));
  const int x_hi = std::min(left.cols - r.width, xr + int(std::ceil(dmax)));
  const int y_lo = std::max(0, yr - band), y_hi = std::min(left.rows - r.height, yr + band);
  if (x_hi < x_lo || y_hi < y_lo) return false;
  const ScoreWindow w = search_scores(left, right(r), x_lo, x_hi, y_lo, y_hi, coarse_above);
  cv::Point at;
  cv::minMaxLoc(w.result, nullptr, nullptr, nullptr, &at);
  return std::abs(w.x0 + at.x - patch_in_left.x) <= tolerance_px;
}

}  // namespace camruler::stereo
