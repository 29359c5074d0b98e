#include "camruler/measure/sheet_region_candidates.h"

#include "camruler/core/line2d.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

namespace camruler::measure {
namespace {

// The line of one side: fitted to the outline points along the segment a-b (away from its ends,
// where corners and covering objects bend the outline), so that it is accurate to a fraction of
// a pixel rather than to the polygon approximation's tolerance.
Line2d side_line(const cv::Point& a, const cv::Point& b, const std::vector<cv::Point>& contour) {
  const cv::Point2d pa(a), pb(b);
  const double len = cv::norm(pb - pa);
  const Line2d chord{pa, (pb - pa) / len};
  std::vector<cv::Point2d> near;
  for (const auto& q : contour) {
    const cv::Point2d p(q);
    const double t = (p - pa).dot(chord.direction) / len;
    if (t > 0.1 && t < 0.9 && std::abs(chord.signed_distance(p)) < 4.0) near.push_back(p);
  }
  if (near.size() < 8) return chord;
  auto fit = fit_line_robust(near, 1.0);
  if (!fit) return chord;
  return fit->line;
}

// Four sides from a convex outline: the four longest edges of its polygon approximation, in
// order, intersected. A corner hidden under an object shows as an extra short edge, which is
// dropped, so the corner is recovered where the two long sides meet.
std::optional<ImageQuad> quad_from_hull(const std::vector<cv::Point>& hull,
                                        const std::vector<cv::Point>& contour) {
  const double perimeter = cv::arcLength(hull, true);
  std::vector<cv::Point> poly;
  for (double eps : {0.01, 0.015, 0.02, 0.03}) {
    cv::approxPolyDP(hull, poly, eps * perimeter, true);
    if (poly.size() <= 8) break;
  }
  if (poly.size() < 4 || poly.size() > 8) return std::nullopt;
  const int n = int(poly.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto edge_len = [&](int i) { return cv::norm(poly[(i + 1) % n] - poly[i]); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return edge_len(a) > edge_len(b); });
  std::vector<int> sides(order.begin(), order.begin() + 4);
  std::sort(sides.begin(), sides.end());
  ImageQuad quad;
  for (int k = 0; k < 4; ++k) {
    const int i = sides[k], j = sides[(k + 1) % 4];
    auto p = intersect(side_line(poly[i], poly[(i + 1) % n], contour),
                       side_line(poly[j], poly[(j + 1) % n], contour));
    if (!p) return std::nullopt;
    quad[(k + 1) % 4] = *p;
  }
  return quad;
}

// The candidate of one region outline, or nothing when it is not roughly a convex quadrilateral.
std::optional<QuadCandidate> candidate_from_outline(const std::vector<cv::Point>& contour,
                                                    double min_area, double to_full) {
  const double area = cv::contourArea(contour);
  if (area < min_area) return std::nullopt;
  std::vector<cv::Point> hull;
  cv::convexHull(contour, hull);
  auto quad = quad_from_hull(hull, contour);
  if (!quad || !quad_is_convex(*quad)) return std::nullopt;
  const ImageQuad q = clockwise(*quad);
  const double qa = quad_signed_area(q);
  const double hull_area = cv::contourArea(hull);
  // Fill ratio: objects on the paper lower it; a non-rectangular blob lowers the hull's fit.
  const double fill = std::min(area / qa, qa / std::max(area, 1.0));
  const double hull_fit = std::min(hull_area / qa, qa / std::max(hull_area, 1.0));
  QuadCandidate c;
  for (int i = 0; i < 4; ++i) c.quad[i] = q[i] * to_full;
  c.prior =
      std::clamp((fill - 0.3) / 0.65, 0.0, 1.0) * std::clamp((hull_fit - 0.8) / 0.18, 0.0, 1.0);
  if (c.prior <= 0.02) return std::nullopt;
  return c;
}

void add_outlines(const cv::Mat& mask, double min_area, double to_full,
                  std::vector<QuadCandidate>& out) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  for (const auto& contour : contours)
    if (auto c = candidate_from_outline(contour, min_area, to_full)) out.push_back(*c);
}

}  // namespace

std::vector<QuadCandidate> bright_region_candidates(const cv::Mat& small_bgr, double to_full) {
  cv::Mat gray, hsv;
  cv::cvtColor(small_bgr, gray, cv::COLOR_BGR2GRAY);
  cv::GaussianBlur(gray, gray, cv::Size(5, 5), 0);
  cv::cvtColor(small_bgr, hsv, cv::COLOR_BGR2HSV);
  cv::Mat sat;
  cv::extractChannel(hsv, sat, 1);
  const cv::Mat low_sat = sat < 90;

  cv::Mat scratch;
  const double otsu = cv::threshold(gray, scratch, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  std::vector<QuadCandidate> out;
  const double min_area = 0.01 * double(small_bgr.cols) * small_bgr.rows;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5));
  // The paper under uneven light is not one level, and a single Otsu split fails on gradients
  // and glare. Saturation is unreliable in dim, tinted light (noise and a warm cast raise it),
  // so every threshold is tried with and without the low-saturation gate.
  constexpr double kFactors[5] = {1.0, 0.8, 1.15, 0.65, 1.3};
  for (int pass = 0; pass < 10; ++pass) {
    const double t = otsu * kFactors[pass % 5];
    if (t >= 250) continue;
    cv::Mat mask = gray > t;
    if (pass < 5) mask &= low_sat;
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
    add_outlines(mask, min_area, to_full, out);
  }
  return out;
}

std::vector<QuadCandidate> edge_region_candidates(const cv::Mat& small_bgr, double to_full) {
  cv::Mat gray;
  cv::cvtColor(small_bgr, gray, cv::COLOR_BGR2GRAY);
  // A wide blur: sensor noise in dim light and fine table texture must not make edges, the
  // paper's outline (a long step) survives it.
  cv::GaussianBlur(gray, gray, cv::Size(0, 0), 1.5);
  std::vector<QuadCandidate> out;
  const double image_area = double(small_bgr.cols) * small_bgr.rows;
  const double min_area = 0.01 * image_area;
  const cv::Mat dilate_kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  for (double high : {20.0, 40.0, 80.0}) {
    cv::Mat edges;
    cv::Canny(gray, edges, high / 2, high, 3, true);
    cv::dilate(edges, edges, dilate_kernel);
    cv::Mat free_area = edges == 0;
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(free_area, labels, stats, centroids, 4);
    for (int k = 1; k < n; ++k) {
      const int area = stats.at<int>(k, cv::CC_STAT_AREA);
      if (area < min_area || area > 0.9 * image_area) continue;
      cv::Mat region = labels == k;
      // Close the thin gaps the dilated edges leave around objects lying on the paper.
      cv::morphologyEx(region, region, cv::MORPH_CLOSE, dilate_kernel);
      add_outlines(region, min_area, to_full, out);
    }
  }
  return out;
}

}  // namespace camruler::measure
