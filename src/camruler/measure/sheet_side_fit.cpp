#include "camruler/measure/sheet_side_fit.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace camruler::measure {
namespace {

// Bilinear sample of a CV_32F image at a sub-pixel position; -1 outside the image.
double sample(const cv::Mat& gray, double x, double y) {
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= gray.cols || y0 + 1 >= gray.rows) return -1;
  const double fx = x - x0, fy = y - y0;
  const float* r0 = gray.ptr<float>(y0);
  const float* r1 = gray.ptr<float>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) +
         fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Smallest edge slope accepted, grey levels per pixel: paper on a white desk differs from it by
// a few levels only.
constexpr double kMinStep = 1.5;

// What counts as the paper's edge in one profile, and where its two levels are read.
struct EdgeCriteria {
  double min_step = kMinStep;    // smallest peak slope, grey levels per pixel
  double level_offset_px = 2.0;  // distance from the edge at which inside and outside are read
  double inlier_px = 1.0;        // distance from the fitted side within which a point is on it
};

struct EdgePoint {
  cv::Point2d point;
  double t = 0;        // position along the side, 0..1
  double inside = 0;   // luma just inside
  double outside = 0;  // luma just outside
};

// The strongest bright-to-dark step along the outward normal within +-search px of p, located by
// a parabola through the gradient peak. The profile is the mean of three parallel profiles
// `spread` px apart along the side: on a light table the paper's edge is a step of a few grey
// levels, and averaging along the (straight) edge lowers the noise without blurring the step.
std::optional<EdgePoint> edge_across(const cv::Mat& gray, const cv::Point2d& p,
                                     const cv::Point2d& outward, double search, double spread,
                                     const EdgeCriteria& criteria) {
  constexpr double kStep = 0.5;
  const int m = int(2 * search / kStep) + 1;
  const cv::Point2d along(-outward.y, outward.x);
  std::vector<double> profile(m);
  for (int k = 0; k < m; ++k) {
    const cv::Point2d q = p + (-search + k * kStep) * outward;
    double sum = 0;
    for (int j = -1; j <= 1; ++j) {
      const cv::Point2d r = q + (j * spread) * along;
      const double v = sample(gray, r.x, r.y);
      if (v < 0) return std::nullopt;
      sum += v;
    }
    profile[k] = sum / 3;
  }
  auto grad = [&](int k) { return (profile[k - 1] - profile[k + 1]) / (2 * kStep); };
  int best = -1;
  double best_g = 0;
  for (int k = 1; k + 1 < m; ++k)
    if (const double g = grad(k); g > best_g) best_g = g, best = k;
  if (best < 2 || best > m - 3 || best_g < criteria.min_step) return std::nullopt;
  const double g0 = grad(best - 1), g1 = best_g, g2 = grad(best + 1);
  const double denom = g0 - 2 * g1 + g2;
  const double offset = std::abs(denom) > 1e-9 ? 0.5 * (g0 - g2) / denom : 0.0;
  EdgePoint e;
  e.point = p + (-search + (best + std::clamp(offset, -0.5, 0.5)) * kStep) * outward;
  // The step's two levels, a little away from the edge (clear of its blur).
  const int reach = int(std::lround(criteria.level_offset_px / kStep));
  e.inside = profile[std::max(0, best - reach)];
  e.outside = profile[std::min(m - 1, best + reach)];
  return e;
}

// Least-squares parabola d(t) = a + b t + c t^2 through the edge points within `band` of the
// line (signed distance d, position t along the side); the sagitta over the side is |c| / 4.
double bow(const std::vector<EdgePoint>& edges, const Line2d& line, double band) {
  cv::Matx33d ata = cv::Matx33d::zeros();
  cv::Vec3d atb(0, 0, 0);
  int count = 0;
  for (const auto& e : edges) {
    const double d = line.signed_distance(e.point);
    if (std::abs(d) > band) continue;
    const cv::Vec3d row(1, e.t, e.t * e.t);
    ata += row * row.t();
    atb += row * d;
    ++count;
  }
  if (count < 8) return 0;
  cv::Vec3d coef;
  if (!cv::solve(ata, atb, coef, cv::DECOMP_CHOLESKY)) return 0;
  return std::abs(coef[2]) / 4;
}

std::optional<SideSupport> fit_side(const cv::Mat& gray, const cv::Point2d& a, const cv::Point2d& b,
                                    const cv::Point2d& outward, double search,
                                    const EdgeCriteria& criteria) {
  const double len = cv::norm(b - a);
  const int n = std::clamp(int(len / 6.0), 16, 160);
  const double spread = std::min(2.0, 0.9 * len / n / 3);
  std::vector<EdgePoint> edges;
  for (int i = 0; i < n; ++i) {
    const double t = 0.05 + 0.9 * (i + 0.5) / n;
    if (auto e = edge_across(gray, a + t * (b - a), outward, search, spread, criteria)) {
      e->t = t;
      edges.push_back(*e);
    }
  }
  if (int(edges.size()) < std::max(6, n / 5)) return std::nullopt;
  std::vector<cv::Point2d> points;
  for (const auto& e : edges) points.push_back(e.point);
  auto fit = fit_line_robust(points, criteria.inlier_px);
  if (!fit) return std::nullopt;
  SideSupport s;
  s.line = fit->line;
  s.samples = n;
  s.inliers = fit->inlier_count;
  s.rms_px = fit->rms;
  double t_min = 1, t_max = 0;
  std::vector<double> steps, insides;
  for (size_t k = 0; k < edges.size(); ++k) {
    if (!fit->inlier[k]) continue;
    t_min = std::min(t_min, edges[k].t);
    t_max = std::max(t_max, edges[k].t);
    steps.push_back(edges[k].inside - edges[k].outside);
    s.inlier_points.push_back(edges[k].point);
    insides.push_back(edges[k].inside);
  }
  s.span = std::max(0.0, t_max - t_min) / 0.9;
  s.bow_px = bow(edges, s.line, std::max(3.0, 0.01 * len));
  s.contrast = median(steps);
  s.inside_luma = median(insides);
  return s;
}

// `skipped`: a side (0-3) left as it is in `quad`, with no support, or -1 for none.
std::optional<QuadFit> fit_once(const cv::Mat& gray, const ImageQuad& quad, double search,
                                const EdgeCriteria& criteria, int skipped = -1) {
  QuadFit fit;
  const cv::Point2d centre = quad_centre(quad);
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d a = quad[i], b = quad[(i + 1) % 4];
    const double len = cv::norm(b - a);
    if (len < 8) return std::nullopt;
    const cv::Point2d d = (b - a) / len;
    cv::Point2d normal(d.y, -d.x);
    if (normal.dot((a + b) * 0.5 - centre) < 0) normal = -normal;
    if (i == skipped) {
      fit.sides[i].line = Line2d{a, d};
      fit.sides[i].samples = 1;
      continue;
    }
    auto side = fit_side(gray, a, b, normal, search, criteria);
    // Under strong fall-off (flash, vignetting) a bright-region outline follows an
    // iso-brightness line inside the paper rather than its edge: search much wider outwards,
    // from just inside the outline to 30 % of the side's length beyond it.
    const double reach = 0.15 * len;
    if (!side)
      side = fit_side(gray, a + normal * (reach - search), b + normal * (reach - search), normal,
                      reach + search, criteria);
    if (!side) return std::nullopt;
    fit.sides[i] = *side;
  }
  int samples = 0, inliers = 0;
  double sum2 = 0;
  for (int i = 0; i < 4; ++i) {
    auto p = intersect(fit.sides[(i + 3) % 4].line, fit.sides[i].line);
    if (!p) return std::nullopt;
    fit.quad[i] = *p;
    samples += fit.sides[i].samples;
    inliers += fit.sides[i].inliers;
    sum2 += fit.sides[i].rms_px * fit.sides[i].rms_px * fit.sides[i].inliers;
  }
  fit.inlier_fraction = double(inliers) / std::max(samples, 1);
  fit.rms_px = std::sqrt(sum2 / std::max(inliers, 1));
  return fit;
}

// Median chromaticity at `offset` px along `outward` from the points, each read as the mean of a
// square of 2 * half_box + 1 px (in grainy photos single pixels carry more noise than colour).
cv::Vec3d chromaticity_near(const cv::Mat& bgr, const std::vector<cv::Point2d>& points,
                            const cv::Point2d& outward, double offset, int half_box) {
  std::array<std::vector<double>, 3> channels;
  for (const cv::Point2d& q : points) {
    const cv::Point2d p = q + offset * outward;
    const int x = int(std::lround(p.x)), y = int(std::lround(p.y));
    if (x < half_box || y < half_box || x + half_box >= bgr.cols || y + half_box >= bgr.rows)
      continue;
    const cv::Scalar v =
        cv::mean(bgr(cv::Rect(x - half_box, y - half_box, 2 * half_box + 1, 2 * half_box + 1)));
    const double sum = v[0] + v[1] + v[2] + 3.0;
    for (int c = 0; c < 3; ++c) channels[c].push_back((v[c] + 1.0) / sum);
  }
  if (channels[0].empty()) return {1.0 / 3, 1.0 / 3, 1.0 / 3};
  return {median(channels[0]), median(channels[1]), median(channels[2])};
}

// The colour beyond each side relative to the paper just inside it (a few px from the edge
// either way, clear of its blur), at the side's inlier edge points.
void add_outside_colour(const cv::Mat& bgr, double offset, int half_box, QuadFit& fit) {
  const cv::Point2d centre = quad_centre(fit.quad);
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d a = fit.quad[i], b = fit.quad[(i + 1) % 4];
    const cv::Point2d d = (b - a) / cv::norm(b - a);
    cv::Point2d outward(d.y, -d.x);
    if (outward.dot((a + b) * 0.5 - centre) < 0) outward = -outward;
    const auto& points = fit.sides[i].inlier_points;
    if (points.empty()) continue;
    const cv::Vec3d out = chromaticity_near(bgr, points, outward, offset, half_box);
    const cv::Vec3d in = chromaticity_near(bgr, points, outward, -offset, half_box);
    cv::Vec3d relative(out[0] / in[0], out[1] / in[1], out[2] / in[2]);
    relative *= 1.0 / (relative[0] + relative[1] + relative[2]);
    fit.sides[i].outside_chromaticity = relative;
  }
}

EdgeCriteria criteria_for_blur(double blur_sigma_px) {
  // A step's peak slope falls with the width of its blur: the lens's own (about a pixel) combined
  // with the smoothing.
  EdgeCriteria criteria;
  criteria.min_step = kMinStep / std::sqrt(1.0 + blur_sigma_px * blur_sigma_px);
  criteria.level_offset_px = 2.0 + 1.5 * blur_sigma_px;
  // Residual grain moves each smoothed edge point more than a pixel; the line through many of
  // them is still accurate.
  criteria.inlier_px = 1.0 + 0.25 * blur_sigma_px;
  return criteria;
}

std::optional<QuadFit> fit_sides(const cv::Mat& gray, const cv::Mat& bgr, const ImageQuad& coarse,
                                 double search_px, double blur_sigma_px, int skipped) {
  CV_Assert(gray.type() == CV_32FC1 && bgr.type() == CV_8UC3 && gray.size() == bgr.size());
  const EdgeCriteria criteria = criteria_for_blur(blur_sigma_px);
  // Two passes: a wide search from the coarse outline, then a narrow one around the first fit
  // (whose sides are then sampled between the refined corners).
  auto first = fit_once(gray, coarse, std::max(search_px, 2.0 * criteria.level_offset_px), criteria,
                        skipped);
  if (!first || !quad_is_convex(first->quad) || quad_signed_area(first->quad) <= 0)
    return std::nullopt;
  auto second =
      fit_once(gray, first->quad, std::max(3.0, criteria.level_offset_px + 1), criteria, skipped);
  QuadFit& fit = second && quad_is_convex(second->quad) && quad_signed_area(second->quad) > 0
                     ? *second
                     : *first;
  measure_outside_colour(bgr, blur_sigma_px, fit);
  fit.inlier_band_px = criteria.inlier_px;
  return fit;
}

}  // namespace

cv::Mat luma_image(const cv::Mat& bgr) {
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  gray.convertTo(gray, CV_32F);
  return gray;
}

std::optional<QuadFit> fit_quad_sides(const cv::Mat& gray, const cv::Mat& bgr,
                                      const ImageQuad& coarse, double search_px,
                                      double blur_sigma_px) {
  return fit_sides(gray, bgr, coarse, search_px, blur_sigma_px, -1);
}

std::optional<QuadFit> fit_quad_sides_but_one(const cv::Mat& gray, const cv::Mat& bgr,
                                              const ImageQuad& coarse, int hidden_side,
                                              double search_px, double blur_sigma_px) {
  CV_Assert(hidden_side >= 0 && hidden_side < 4);
  return fit_sides(gray, bgr, coarse, search_px, blur_sigma_px, hidden_side);
}

void measure_outside_colour(const cv::Mat& bgr, double blur_sigma_px, QuadFit& fit) {
  // Read clear of the edge's blur, over squares as wide as the smoothing against noise.
  const int half_box = int(std::lround(blur_sigma_px / 2));
  add_outside_colour(bgr, 4.0 + half_box + blur_sigma_px, half_box, fit);
}

std::optional<EdgeSample> paper_edge_near(const cv::Mat& gray, const cv::Point2d& p,
                                          const cv::Point2d& outward, double search_px,
                                          double blur_sigma_px) {
  const EdgeCriteria criteria = criteria_for_blur(blur_sigma_px);
  auto e = edge_across(gray, p, outward, std::max(search_px, criteria.level_offset_px + 1.0), 1.0,
                       criteria);
  if (!e) return std::nullopt;
  return EdgeSample{e->point, e->inside, e->outside};
}

}  // namespace camruler::measure
