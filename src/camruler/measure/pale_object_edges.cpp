#include "camruler/measure/pale_object_edges.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace camruler::measure {
namespace {

// Canny works on 16-bit gradients: ratio steps are scaled to this many units per 1.0.
constexpr double kGradientUnits = 1000.0;

cv::Mat outline_edges(const cv::Mat& luma_ratio, const cv::Mat& on_sheet, double px_per_mm,
                      const EnclosedRegionOptions& options) {
  cv::Mat smooth, dx, dy;
  cv::GaussianBlur(luma_ratio, smooth, cv::Size(0, 0), 0.8);
  // Gradients per millimetre (Sobel's 3x3 weights sum to 8 per pixel of step), so that one
  // threshold holds on the coarse and the fine grid alike.
  cv::Sobel(smooth, dx, CV_32F, 1, 0, 3, px_per_mm / 8);
  cv::Sobel(smooth, dy, CV_32F, 0, 1, 3, px_per_mm / 8);
  cv::Mat magnitude;
  cv::magnitude(dx, dy, magnitude);
  // Noise: the median gradient of the paper (objects cover far less than half of it).
  std::vector<float> values;
  values.reserve(size_t(cv::countNonZero(on_sheet)));
  for (int y = 0; y < magnitude.rows; y += 2) {
    const float* m = magnitude.ptr<float>(y);
    const uchar* s = on_sheet.ptr<uchar>(y);
    for (int x = 0; x < magnitude.cols; x += 2)
      if (s[x]) values.push_back(m[x]);
  }
  if (values.empty()) return cv::Mat::zeros(luma_ratio.size(), CV_8U);
  auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  // A photo's edge spreads a step of s over about half a millimetre.
  const double high = std::max(options.noise_factor * *mid, 2.0 * options.min_step);
  cv::Mat dx16, dy16, edges;
  dx.convertTo(dx16, CV_16S, kGradientUnits);
  dy.convertTo(dy16, CV_16S, kGradientUnits);
  cv::Canny(dx16, dy16, edges, 0.5 * high * kGradientUnits, high * kGradientUnits, true);
  return edges & on_sheet;
}

}  // namespace

cv::Mat regions_enclosed_by_edges(const cv::Mat& luma_ratio, const cv::Mat& on_sheet,
                                  double px_per_mm, const EnclosedRegionOptions& options) {
  cv::Mat out = cv::Mat::zeros(luma_ratio.size(), CV_8U);
  if (luma_ratio.empty() || luma_ratio.size() != on_sheet.size()) return out;
  const cv::Mat edges = outline_edges(luma_ratio, on_sheet, px_per_mm, options);
  const int gap = std::max(1, int(std::round(options.gap_mm * px_per_mm / 2)));
  const cv::Mat gap_kernel =
      cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * gap + 1, 2 * gap + 1));
  cv::Mat barrier;
  cv::dilate(edges, barrier, gap_kernel);
  barrier |= ~on_sheet;

  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(~barrier, labels, stats, centroids, 4, CV_32S);
  // Regions that reach the edge of the sheet are the paper around the objects (a pale object
  // across the edge is not told from a darkened corner of the paper this way).
  cv::Mat off_sheet_ring;
  cv::dilate(~on_sheet, off_sheet_ring, gap_kernel, cv::Point(-1, -1), 2);
  std::vector<bool> reaches_edge(size_t(count), false);
  std::vector<double> unlike_paper(size_t(count), 0.0);
  reaches_edge[0] = true;
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const uchar* r = off_sheet_ring.ptr<uchar>(y);
    const float* v = luma_ratio.ptr<float>(y);
    for (int x = 0; x < labels.cols; ++x) {
      if (r[x]) reaches_edge[size_t(l[x])] = true;
      unlike_paper[size_t(l[x])] += std::abs(1.0 - v[x]);
    }
  }
  const double min_area_px = options.min_area_mm2 * px_per_mm * px_per_mm;
  cv::Mat enclosed = cv::Mat::zeros(luma_ratio.size(), CV_8U);
  std::vector<uchar> keep(size_t(count), 0);
  for (int label = 1; label < count; ++label) {
    const double area = stats.at<int>(label, cv::CC_STAT_AREA);
    const bool paper = reaches_edge[size_t(label)];
    // Loops of handwriting and boxes drawn on the sheet enclose small regions of bare paper.
    const bool drawn_loop = unlike_paper[size_t(label)] < options.paper_like_departure * area &&
                            area < options.min_paper_like_area_mm2 * px_per_mm * px_per_mm;
    keep[size_t(label)] = !paper && !drawn_loop && area >= min_area_px / 2;
  }
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    uchar* e = enclosed.ptr<uchar>(y);
    for (int x = 0; x < labels.cols; ++x) e[x] = keep[size_t(l[x])] ? 255 : 0;
  }
  // Give back the edge band the barrier took from each region: it then ends one pixel short of
  // the outline's innermost edge pixels.
  cv::dilate(enclosed, out, gap_kernel);
  out &= on_sheet;
  cv::Mat filled_labels;
  const int filled =
      cv::connectedComponentsWithStats(out, filled_labels, stats, centroids, 8, CV_32S);
  // One pass over the pixels, not one per small region (a written sheet has hundreds).
  std::vector<uchar> too_small(size_t(filled), 0);
  for (int label = 1; label < filled; ++label)
    too_small[size_t(label)] = stats.at<int>(label, cv::CC_STAT_AREA) < min_area_px;
  for (int y = 0; y < out.rows; ++y) {
    const int* l = filled_labels.ptr<int>(y);
    uchar* o = out.ptr<uchar>(y);
    for (int x = 0; x < out.cols; ++x)
      if (too_small[size_t(l[x])]) o[x] = 0;
  }
  return out;
}

}  // namespace camruler::measure
