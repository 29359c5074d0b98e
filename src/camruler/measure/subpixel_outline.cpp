#include "camruler/measure/subpixel_outline.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler::measure {
namespace {

float sample(const cv::Mat& f32, double x, double y) {
  const int x0 = std::clamp(int(std::floor(x)), 0, f32.cols - 2),
            y0 = std::clamp(int(std::floor(y)), 0, f32.rows - 2);
  const double fx = std::clamp(x - x0, 0.0, 1.0), fy = std::clamp(y - y0, 0.0, 1.0);
  const float* r0 = f32.ptr<float>(y0);
  const float* r1 = f32.ptr<float>(y0 + 1);
  return float((1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) +
               fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]));
}

// Where the level, walked outwards from inside along `normal`, drops below the threshold
// (in units of the normal from p; 0.5 when it never does within the walk).
double crossing(const cv::Mat& level, const cv::Point2d& p, const cv::Point2d& normal,
                double threshold) {
  double s_prev = -1.0;
  float v_prev = sample(level, p.x + s_prev * normal.x, p.y + s_prev * normal.y);
  for (double s = -0.75; s <= 1.75; s += 0.25) {
    const float v = sample(level, p.x + s * normal.x, p.y + s * normal.y);
    if (v_prev >= threshold && v < threshold)
      return s_prev + (v_prev - threshold) / std::max(1e-6f, v_prev - v) * (s - s_prev);
    s_prev = s;
    v_prev = v;
  }
  return 0.5;
}

}  // namespace

std::vector<cv::Point2d> subpixel_outline(const cv::Mat& mask, const cv::Mat& level,
                                          double threshold, int min_points) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty() || level.cols < 2 || level.rows < 2) return {};
  const auto& c = *std::max_element(
      contours.begin(), contours.end(),
      [](const auto& a, const auto& b) { return cv::contourArea(a) < cv::contourArea(b); });
  const int n = int(c.size());
  if (n < min_points) return {};
  const double orientation = cv::contourArea(c, true) > 0 ? 1.0 : -1.0;
  std::vector<cv::Point2d> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    const cv::Point2d prev(c[(i - 3 + n) % n]), next(c[(i + 3) % n]), p(c[i]);
    const cv::Point2d t = next - prev;
    const double len = std::hypot(t.x, t.y);
    if (len == 0) {
      out.push_back(p);
      continue;
    }
    const cv::Point2d normal = orientation * cv::Point2d(t.y, -t.x) / len;  // outwards
    out.push_back(p + crossing(level, p, normal, threshold) * normal);
  }
  std::vector<cv::Point2d> smooth(out.size());
  const int half = n >= 20 ? 2 : 0;
  for (int i = 0; i < n; ++i) {
    cv::Point2d sum(0, 0);
    for (int k = -half; k <= half; ++k) sum += out[(i + k + n) % n];
    smooth[i] = sum / double(2 * half + 1);
  }
  return smooth;
}

}  // namespace camruler::measure
