#include "camruler/measure/sheet_detector.h"

#include "camruler/core/camera_from_homography.h"
#include "camruler/core/line2d.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace camruler::measure {
namespace {

using Quad = std::array<cv::Point2d, 4>;

struct Candidate {
  Quad quad;         // image px (full resolution), clockwise as displayed
  double score = 0;  // coarse plausibility, 0..1
  double area_px = 0;
};

double quad_area(const Quad& q) {
  double a = 0;
  for (int i = 0; i < 4; ++i) a += q[i].x * q[(i + 1) % 4].y - q[(i + 1) % 4].x * q[i].y;
  return a / 2.0;
}

bool is_convex(const Quad& q) {
  int sign = 0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d a = q[(i + 1) % 4] - q[i], b = q[(i + 2) % 4] - q[(i + 1) % 4];
    const double cross = a.x * b.y - a.y * b.x;
    const int s = cross > 0 ? 1 : -1;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return true;
}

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
std::optional<Quad> quad_from_hull(const std::vector<cv::Point>& hull,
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
  Quad quad;
  for (int k = 0; k < 4; ++k) {
    const int i = sides[k], j = sides[(k + 1) % 4];
    auto p = intersect(side_line(poly[i], poly[(i + 1) % n], contour),
                       side_line(poly[j], poly[(j + 1) % n], contour));
    if (!p) return std::nullopt;
    quad[(k + 1) % 4] = *p;
  }
  return quad;
}

// Bright, low-saturation regions at several thresholds: the paper under uneven light is not one
// level, and a single Otsu split fails on gradients and glare.
std::vector<Candidate> find_candidates(const cv::Mat& small_bgr, double to_full) {
  cv::Mat gray, hsv;
  cv::cvtColor(small_bgr, gray, cv::COLOR_BGR2GRAY);
  cv::GaussianBlur(gray, gray, cv::Size(5, 5), 0);
  cv::cvtColor(small_bgr, hsv, cv::COLOR_BGR2HSV);
  cv::Mat sat;
  cv::extractChannel(hsv, sat, 1);
  cv::Mat low_sat = sat < 90;

  cv::Mat scratch;
  const double otsu = cv::threshold(gray, scratch, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  std::vector<Candidate> out;
  const double image_area = double(small_bgr.cols) * small_bgr.rows;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5));
  // Saturation is unreliable in dim, tinted light (noise and a warm cast raise it), so every
  // threshold is tried with and without the low-saturation gate.
  for (int pass = 0; pass < 10; ++pass) {
    const double factors[5] = {1.0, 0.8, 1.15, 0.65, 1.3};
    const double t = otsu * factors[pass % 5];
    if (t >= 250) continue;
    cv::Mat mask = gray > t;
    if (pass < 5) mask &= low_sat;
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    for (const auto& contour : contours) {
      const double area = cv::contourArea(contour);
      if (area < 0.01 * image_area) continue;
      std::vector<cv::Point> hull;
      cv::convexHull(contour, hull);
      auto quad = quad_from_hull(hull, contour);
      if (!quad || !is_convex(*quad)) continue;
      double qa = quad_area(*quad);
      if (qa < 0) {  // make clockwise as displayed (positive area in y-down coordinates)
        std::reverse(quad->begin(), quad->end());
        qa = -qa;
      }
      const double hull_area = cv::contourArea(hull);
      // Fill ratio: objects on the paper lower it a little; a non-rectangular blob a lot.
      const double fill = std::min(area / qa, qa / std::max(area, 1.0));
      const double hull_fit = std::min(hull_area / qa, qa / std::max(hull_area, 1.0));
      Candidate c;
      for (int i = 0; i < 4; ++i) c.quad[i] = (*quad)[i] * to_full;
      c.area_px = qa * to_full * to_full;
      c.score =
          std::clamp((fill - 0.5) / 0.45, 0.0, 1.0) * std::clamp((hull_fit - 0.8) / 0.18, 0.0, 1.0);
      if (c.score > 0.05) out.push_back(c);
    }
  }
  return out;
}

// Bilinear sample of the luma of a BGR image at a sub-pixel position.
double luma_at(const cv::Mat& bgr, double x, double y) {
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= bgr.cols || y0 + 1 >= bgr.rows) return -1;
  const double fx = x - x0, fy = y - y0;
  auto l = [&](int xx, int yy) {
    const cv::Vec3b& p = bgr.at<cv::Vec3b>(yy, xx);
    return 0.114 * p[0] + 0.587 * p[1] + 0.299 * p[2];
  };
  return (1 - fy) * ((1 - fx) * l(x0, y0) + fx * l(x0 + 1, y0)) +
         fy * ((1 - fx) * l(x0, y0 + 1) + fx * l(x0 + 1, y0 + 1));
}

struct SideFit {
  Line2d line;
  int samples = 0;
  int inliers = 0;
  double rms = 0;
};

// Sub-pixel edge points along one side: for samples along the side, the strongest bright-to-dark
// step along the outward normal within +-search px, located by a parabola through the gradient
// peak; then a robust line through them.
std::optional<SideFit> refine_side(const cv::Mat& bgr, const cv::Point2d& a, const cv::Point2d& b,
                                   const cv::Point2d& outward, double search, double min_step) {
  const double len = cv::norm(b - a);
  const int n = std::clamp(int(len / 6.0), 16, 160);
  const double step = 0.5;
  const int m = int(2 * search / step) + 1;
  std::vector<double> profile(m), grad(m);
  std::vector<cv::Point2d> points;
  for (int i = 0; i < n; ++i) {
    const double t = 0.05 + 0.9 * (i + 0.5) / n;
    const cv::Point2d p = a + t * (b - a);
    bool ok = true;
    for (int k = 0; k < m && ok; ++k) {
      const cv::Point2d q = p + (-search + k * step) * outward;
      profile[k] = luma_at(bgr, q.x, q.y);
      ok = profile[k] >= 0;
    }
    if (!ok) continue;
    int best = -1;
    double best_g = 0;
    for (int k = 1; k + 1 < m; ++k) {
      grad[k] = (profile[k - 1] - profile[k + 1]) / (2 * step);  // positive: bright inside
      if (grad[k] > best_g) {
        best_g = grad[k];
        best = k;
      }
    }
    if (best < 2 || best > m - 3 || best_g < min_step) continue;
    const double g0 = grad[best - 1], g1 = grad[best], g2 = grad[best + 1];
    const double denom = g0 - 2 * g1 + g2;
    const double offset = std::abs(denom) > 1e-9 ? 0.5 * (g0 - g2) / denom : 0.0;
    points.push_back(p + (-search + (best + std::clamp(offset, -0.5, 0.5)) * step) * outward);
  }
  if (int(points.size()) < std::max(6, n / 4)) return std::nullopt;
  auto fit = fit_line_robust(points, 1.0);
  if (!fit) return std::nullopt;
  return SideFit{fit->line, n, fit->inlier_count, fit->rms};
}

struct Refined {
  Quad quad;
  double inlier_fraction = 0;
  double rms = 0;
};

std::optional<Refined> refine_quad(const cv::Mat& bgr, const Quad& quad, double search) {
  std::array<SideFit, 4> sides;
  const cv::Point2d centre = (quad[0] + quad[1] + quad[2] + quad[3]) * 0.25;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d a = quad[i], b = quad[(i + 1) % 4];
    const cv::Point2d d = (b - a) / cv::norm(b - a);
    cv::Point2d normal(d.y, -d.x);
    if (normal.dot((a + b) * 0.5 - centre) < 0) normal = -normal;
    auto side = refine_side(bgr, a, b, normal, search, 4.0);
    // Under strong fall-off (flash, vignetting) the bright-region outline follows an
    // iso-brightness line inside the paper rather than its edge: search much wider outwards.
    // The window runs from just inside the outline to 30 % of the side's length beyond it.
    const double reach = 0.15 * cv::norm(b - a);
    if (!side)
      side = refine_side(bgr, a + normal * (reach - search), b + normal * (reach - search), normal,
                         reach + search, 4.0);
    if (!side) return std::nullopt;
    sides[i] = *side;
  }
  Refined r;
  int samples = 0, inliers = 0;
  double sum2 = 0;
  for (int i = 0; i < 4; ++i) {
    auto p = intersect(sides[(i + 3) % 4].line, sides[i].line);
    if (!p) return std::nullopt;
    r.quad[i] = *p;
    samples += sides[i].samples;
    inliers += sides[i].inliers;
    sum2 += sides[i].rms * sides[i].rms * sides[i].inliers;
  }
  r.inlier_fraction = double(inliers) / std::max(samples, 1);
  r.rms = std::sqrt(sum2 / std::max(inliers, 1));
  return r;
}

// Numbers the corners as the sheet frame does (0:(0,0) 1:(short,0) 2:(short,long) 3:(0,long)),
// deciding which pair of sides is long from the focal length the quadrilateral implies.
struct Oriented {
  Quad corners;
  double aspect_error = 0;  // |log(measured aspect / reference aspect)|
  std::optional<double> focal;
};

Oriented orient(const Quad& q, const ReferenceSpec& ref, const cv::Size& image_size) {
  const Quad unit{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  const auto image_from_unit = PlaneHomography::from_points(unit, q);
  const cv::Point2d principal(image_size.width / 2.0, image_size.height / 2.0);
  Oriented out;
  double f = 0.9 * std::max(image_size.width, image_size.height);  // typical phone camera
  if (image_from_unit) {
    out.focal = focal_from_homography(image_from_unit->matrix(), principal);
    const double max_side = std::max(image_size.width, image_size.height);
    if (out.focal && (*out.focal < 0.3 * max_side || *out.focal > 6 * max_side)) out.focal.reset();
    if (out.focal) f = *out.focal;
  }
  double ratio = cv::norm(q[3] - q[0]) / cv::norm(q[1] - q[0]);  // side 0-3 over side 0-1
  auto ratio_for = [&](double focal) {
    const cv::Matx33d K(focal, 0, principal.x, 0, focal, principal.y, 0, 0, 1);
    return axis_scale_ratio(image_from_unit->matrix(), K);
  };
  bool focal_fits = false;
  if (image_from_unit && out.focal) {
    ratio = ratio_for(f);
    const double m = ratio >= 1 ? ratio : 1 / ratio;
    // Near-degenerate views give a focal length from noise; trust it only if it explains the
    // reference's proportions.
    focal_fits = std::abs(std::log(m / ref.aspect())) < 0.1;
    if (!focal_fits) out.focal.reset();
  }
  if (image_from_unit && !focal_fits) {
    // Focal length undetermined (one or both vanishing points at infinity): the aspect depends
    // on it, so take the plausible focal length that fits the reference best.
    const double max_side = std::max(image_size.width, image_size.height);
    double best_err = 1e9;
    for (double k = 0.5; k <= 2.5; k += 0.05) {
      const double r = ratio_for(k * max_side);
      const double m = r >= 1 ? r : 1 / r;
      const double err = std::abs(std::log(m / ref.aspect()));
      if (err < best_err) best_err = err, ratio = r;
    }
  }
  // ratio > 1: side 0-3 is long, so corner order q0 q1 q2 q3 already runs short side first.
  int start = ratio >= 1.0 ? 0 : 1;
  const double measured = ratio >= 1.0 ? ratio : 1.0 / ratio;
  out.aspect_error = std::abs(std::log(measured / ref.aspect()));
  // Of the two numberings that start on a short side, take the one whose corner 0 is nearest
  // the image's top-left, so that the sheet frame is upright in the picture when possible.
  const int alt = start + 2;
  auto score = [&](int s) { return q[s % 4].x + q[s % 4].y; };
  if (score(alt) < score(start)) start = alt;
  for (int i = 0; i < 4; ++i) out.corners[i] = q[(start + i) % 4];
  return out;
}

double gaussian_score(double x, double sigma) {
  return std::exp(-0.5 * (x / sigma) * (x / sigma));
}

bool inside_image(const Quad& q, const cv::Size& size, double margin) {
  for (const auto& p : q)
    if (p.x < -margin || p.y < -margin || p.x > size.width - 1 + margin ||
        p.y > size.height - 1 + margin)
      return false;
  return true;
}

std::optional<SheetDetection> evaluate_candidate(const cv::Mat& bgr, const Candidate& c,
                                                 const ReferenceSpec& ref, double coarse_px) {
  // Two passes: a wide search from the coarse outline, then a narrow one around the first fit.
  auto first = refine_quad(bgr, c.quad, std::max(6.0, 4.0 * coarse_px));
  if (!first) return std::nullopt;
  auto refined = refine_quad(bgr, first->quad, 3.0);
  if (!refined) refined = first;
  if (!is_convex(refined->quad) || quad_area(refined->quad) <= 0) return std::nullopt;
  const Oriented o = orient(refined->quad, ref, bgr.size());
  SheetDetection det;
  det.corners_in_image = o.corners;
  det.focal_px = o.focal;
  det.edge_rms_px = refined->rms;
  det.edge_inlier_fraction = refined->inlier_fraction;
  const Quad sheet_mm{{{0, 0}, {ref.short_mm, 0}, {ref.short_mm, ref.long_mm}, {0, ref.long_mm}}};
  auto H = PlaneHomography::from_points(o.corners, sheet_mm);
  if (!H) return std::nullopt;
  det.sheet_from_image = *H;
  const cv::Point2d d = o.corners[3] - o.corners[0];
  det.landscape_in_image = std::abs(d.x) > std::abs(d.y);
  // Confidence: how much of each side is a clean edge, how straight it is, whether the shape
  // has the reference's proportions, and how plausible the coarse region was.
  const double edge_term = std::clamp((refined->inlier_fraction - 0.25) / 0.75, 0.0, 1.0);
  const double rms_term = gaussian_score(std::max(0.0, refined->rms - 0.35), 0.6);
  const double aspect_term = gaussian_score(o.aspect_error, 0.12);
  const double region_term = 0.5 + 0.5 * c.score;
  det.confidence = std::clamp(edge_term * rms_term * aspect_term * region_term, 0.0, 1.0);
  return det;
}

bool quads_overlap(const Quad& a, const Quad& b) {
  const cv::Point2d ca = (a[0] + a[1] + a[2] + a[3]) * 0.25;
  std::vector<cv::Point2f> pb(b.begin(), b.end());
  return cv::pointPolygonTest(pb, cv::Point2f(ca), false) >= 0;
}

}  // namespace

SheetReport detect_sheet(const cv::Mat& bgr, const SheetDetectorOptions& options) {
  SheetReport report;
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    report.reason = "the image is empty or not a colour image";
    return report;
  }
  const double scale =
      std::min(1.0, double(options.coarse_max_side_px) / std::max(bgr.cols, bgr.rows));
  cv::Mat small;
  if (scale < 1.0)
    cv::resize(bgr, small, cv::Size(), scale, scale, cv::INTER_AREA);
  else
    small = bgr;
  std::vector<Candidate> candidates = find_candidates(small, 1.0 / scale);
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.area_px * a.score > b.area_px * b.score;
  });

  struct Scored {
    SheetDetection det;
    Candidate cand;
  };
  // Every candidate is refined (the thresholds give different outlines of the same sheet, and
  // the best-fitting one wins); overlapping results are merged afterwards.
  std::vector<Scored> evaluated;
  for (const Candidate& c : candidates) {
    if (evaluated.size() >= 12) break;
    if (auto det = evaluate_candidate(bgr, c, options.reference, 1.0 / scale))
      evaluated.push_back({*det, c});
  }
  std::sort(evaluated.begin(), evaluated.end(),
            [](const Scored& a, const Scored& b) { return a.det.confidence > b.det.confidence; });
  std::vector<Scored> found;
  for (const Scored& e : evaluated) {
    bool duplicate = false;
    for (const Scored& f : found)
      duplicate |= quads_overlap(e.det.corners_in_image, f.det.corners_in_image) ||
                   quads_overlap(f.det.corners_in_image, e.det.corners_in_image);
    if (!duplicate) found.push_back(e);
  }
  if (found.empty()) {
    report.failure = SheetFailure::kNotFound;
    report.reason = "no " + options.reference.name +
                    " sheet found: make sure the whole sheet is in the photo, on a darker surface, "
                    "and not mostly covered";
    return report;
  }
  const Scored& best = found.front();
  report.best_candidate = best.det;
  int confident = 0;
  for (const Scored& s : found) confident += s.det.confidence >= options.min_confidence;
  if (confident >= 2) {
    report.failure = SheetFailure::kMultiple;
    report.reason = "two or more reference sheets found: leave exactly one in the photo";
    return report;
  }
  if (!inside_image(best.det.corners_in_image, bgr.size(), 2.0)) {
    report.failure = SheetFailure::kPartial;
    report.reason =
        "the sheet is cut off by the edge of the photo: step back or zoom out so that "
        "all four corners are in view";
    return report;
  }
  if (best.det.confidence < options.min_confidence) {
    report.failure = SheetFailure::kLowConfidence;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f", best.det.confidence);
    report.reason = std::string("the sheet was found only with confidence ") + buf +
                    ", below the gate: photograph it flatter, better lit and less covered";
    return report;
  }
  report.sheet = best.det;
  report.failure = SheetFailure::kNone;
  return report;
}

}  // namespace camruler::measure
