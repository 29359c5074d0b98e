#include "camruler/measure/sheet_outline_margin.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace camruler::measure {
namespace {

// The margin must be at least this many small-image pixels to be judged.
constexpr double kMinMarginPx = 40;
// Corners closer than this fraction of the outer outline's diagonal are shared.
constexpr double kSharedCorner = 0.02;
// Brightness: the margin's distance from the table, as a fraction of the paper-table step.
constexpr double kSameAsTable = 0.3;
// Texture: the margin's 5-95 % range within this fraction (+2 grey levels) of the table's.
constexpr double kSameTexture = 0.5;
// A table is textured when its 5-95 % range is this many times the paper's spread (+6 levels):
// for Gaussian noise alone the range is 3.3 spreads.
constexpr double kTexturedTable = 4.0;

cv::Mat filled(const cv::Size& size, const ImageQuad& q, double scale) {
  cv::Mat m = cv::Mat::zeros(size, CV_8U);
  std::vector<cv::Point> p;
  for (const auto& c : q)
    p.emplace_back(int(std::lround(c.x * scale)), int(std::lround(c.y * scale)));
  cv::fillConvexPoly(m, p, cv::Scalar(255));
  return m;
}

// Level and spread of the masked pixels: the median; 1.4826 x the median absolute deviation (a
// standard deviation for Gaussian noise, unmoved by an object across a band); and the range
// from the 5th to the 95th percentile, which the specks or grain of a textured table widen.
struct Stats {
  double level = 0, spread = 0, range = 0;
  int count = 0;
};

Stats stats_in(const cv::Mat& luma, const cv::Mat& mask) {
  std::array<int, 256> histogram{};
  Stats s;
  for (int y = 0; y < luma.rows; ++y) {
    const uchar* l = luma.ptr<uchar>(y);
    const uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < luma.cols; ++x)
      if (m[x]) ++histogram[l[x]], ++s.count;
  }
  if (s.count == 0) return s;
  auto percentile = [&](const std::array<int, 256>& h, double q) {
    int seen = 0;
    for (int v = 0; v < 256; ++v)
      if ((seen += h[v]) >= q * s.count) return v;
    return 255;
  };
  const int median = percentile(histogram, 0.5);
  std::array<int, 256> deviations{};
  for (int v = 0; v < 256; ++v) deviations[std::abs(v - median)] += histogram[v];
  s.level = median;
  s.spread = 1.4826 * percentile(deviations, 0.5);
  s.range = percentile(histogram, 0.95) - percentile(histogram, 0.05);
  return s;
}

}  // namespace

bool margin_is_table(const cv::Mat& small_luma, double scale, const ImageQuad& inner,
                     const ImageQuad& outer) {
  CV_Assert(small_luma.type() == CV_8UC1);
  // Only two outlines of one sheet that differ in a side or two: with fewer corners in common the
  // inner one is an object, and the margin is paper strewn with other objects.
  const double near = kSharedCorner * quad_diagonal(outer);
  int shared = 0;
  for (const auto& c : inner)
    shared += std::any_of(outer.begin(), outer.end(),
                          [&](const cv::Point2d& o) { return cv::norm(c - o) < near; });
  if (shared < 2) return false;
  const cv::Mat in = filled(small_luma.size(), inner, scale);
  const cv::Mat out = filled(small_luma.size(), outer, scale);
  const cv::Mat margin = out & ~in;
  const int margin_px = cv::countNonZero(margin);
  if (margin_px < kMinMarginPx) return false;
  // Bands as wide as the margin is on average (its area over the outer perimeter), at least 3 px:
  // the paper just inside the inner outline and the table just beyond the outer one.
  double perimeter = 0;
  for (int i = 0; i < 4; ++i) perimeter += cv::norm(outer[(i + 1) % 4] - outer[i]) * scale;
  const int width = std::clamp(int(std::lround(2.0 * margin_px / std::max(perimeter, 1.0))), 3, 15);
  const cv::Mat kernel =
      cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * width + 1, 2 * width + 1));
  // Both bands start two pixels off the outline, clear of the edge's blur.
  const cv::Mat clear = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5));
  cv::Mat inside, shrunk, outside, grown;
  cv::erode(in, inside, clear);
  cv::erode(inside, shrunk, kernel);
  cv::dilate(out, outside, clear);
  cv::dilate(outside, grown, kernel);
  const Stats paper = stats_in(small_luma, inside & ~shrunk);
  const Stats table = stats_in(small_luma, grown & ~outside);
  const Stats between = stats_in(small_luma, margin);
  if (paper.count == 0 || table.count == 0) return false;
  // Only a textured table is told from paper in shade (flash fall-off darkens the paper's far
  // side to a plain table's grey).
  if (table.range < kTexturedTable * paper.spread + 6.0) return false;
  const double step = std::abs(paper.level - table.level);
  return std::abs(between.level - table.level) < kSameAsTable * step &&
         std::abs(between.range - table.range) < kSameTexture * table.range + 2.0;
}

}  // namespace camruler::measure
