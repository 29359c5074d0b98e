#include "camruler/stereo/ncc_matcher.h"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace camruler::stereo {

const char* match_method_name(MatchMethod method) {
  switch (method) {
    case MatchMethod::kWholeBox:
      return "box";
    case MatchMethod::kPatches:
      return "patches";
  }
  return "?";
}

double parabolic_peak_offset(double before, double at, double after) {
  const double denominator = before - 2 * at + after;
  if (!(denominator < 0)) return 0;  // not a maximum (flat or NaN): no refinement
  return std::clamp(0.5 * (before - after) / denominator, -0.5, 0.5);
}

namespace {

struct Peak {
  bool ok = false;
  std::string reason;
  double score = 0;
  int x_int = 0;     // template top-left in the right image at the integer peak
  double x_sub = 0;  // ... refined
  double y_sub = 0;
  bool at_range_end = false;  // the best score lies on either end of [dmin, dmax]
};

// Where templ correlates best in `image` with its top-left in [x_lo, x_hi] x [y_lo, y_hi] (all
// inside the image): the correlation scores around that point at full resolution, plus where
// they start. Templates larger than coarse_above px are first located on a level reduced 2x or
// 4x over the whole range, then searched at full resolution only around the coarse peak.
struct ScoreWindow {
  cv::Mat result;  // CV_32F, TM_CCOEFF_NORMED, top-left (x0, y0)
  int x0 = 0, y0 = 0;
};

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

// Best position of left(t) in the right image with x in [t.x - dmax, t.x - dmin], rows t.y +- band.
Peak match_rect(const cv::Mat& left, const cv::Mat& right, const cv::Rect& t, double dmin,
                double dmax, int band, int coarse_above) {
  Peak peak;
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

double stddev_of(const cv::Mat& m) {
  cv::Scalar mean, sd;
  cv::meanStdDev(m, mean, sd);
  return sd[0];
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

// d = a u + c through the points with the most inliers (|d - fit| <= tolerance(fit)), then
// refined by least squares on them; every pair is tried, so the result is reproducible.
struct SlantedDisparity {
  double a = 0, c = 0;
  int inliers = 0;
  std::vector<bool> inlier;
};

std::optional<SlantedDisparity> fit_slanted_disparity(const std::vector<cv::Point2d>& at,
                                                      const std::vector<double>& d,
                                                      double (*tolerance)(double)) {
  const size_t n = d.size();
  if (n < 6) return std::nullopt;
  SlantedDisparity best;
  auto count = [&](double a, double c, std::vector<bool>* flags) {
    int k = 0;
    for (size_t i = 0; i < n; ++i) {
      const double fit = a * at[i].x + c;
      const bool in = std::abs(d[i] - fit) <= tolerance(fit);
      k += in;
      if (flags) (*flags)[i] = in;
    }
    return k;
  };
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      if (std::abs(at[i].x - at[j].x) < 1) continue;  // one column: no slope
      const double a = (d[j] - d[i]) / (at[j].x - at[i].x), c = d[i] - a * at[i].x;
      const int k = count(a, c, nullptr);
      if (k > best.inliers) best = {a, c, k, {}};
    }
  if (best.inliers < 6) return std::nullopt;
  for (int round = 0; round < 2; ++round) {
    best.inlier.assign(n, false);
    count(best.a, best.c, &best.inlier);
    double su = 0, sd = 0, suu = 0, sud = 0, m = 0;
    for (size_t i = 0; i < n; ++i)
      if (best.inlier[i]) {
        su += at[i].x, sd += d[i], suu += at[i].x * at[i].x, sud += at[i].x * d[i], ++m;
      }
    const double den = m * suu - su * su;
    if (m < 2 || std::abs(den) < 1e-9) break;
    best.a = (m * sud - su * sd) / den;
    best.c = (sd - best.a * su) / m;
  }
  best.inlier.assign(n, false);
  best.inliers = count(best.a, best.c, &best.inlier);
  return best;
}

double cluster_tolerance(double d) {
  return std::max(0.5, 0.04 * std::abs(d));
}

// The median disparity over the pixels a slanted object covers, from the fitted disparity at
// sample points spread evenly over its box. An object of constant height (a vehicle's side)
// looks taller where it is nearer: its image height at a column is proportional to the
// disparity there, and its nearest column spans the whole box. So each sample counts with
// weight d / d_max; an even median would take the box's far end, where the object covers only
// a strip of the box, as fully covered, and lean far.
double median_over_slanted_object(std::vector<double> fitted) {
  std::sort(fitted.begin(), fitted.end());
  const double d_max = fitted.back();
  if (!(d_max > 0)) return d_max;
  double total = 0;
  for (double d : fitted) total += std::clamp(d / d_max, 0.0, 1.0);
  double sum = 0;
  for (double d : fitted) {
    sum += std::clamp(d / d_max, 0.0, 1.0);
    if (sum >= total / 2) return d;
  }
  return d_max;
}

}  // namespace

StereoMatch match_in_right(const cv::Mat& left_gray, const cv::Mat& right_gray,
                           const cv::Rect2d& box_in_left, const MatchOptions& options) {
  return match_in_right(left_gray, right_gray, box_in_left, options, {});
}

StereoMatch match_in_right(const cv::Mat& left_gray, const cv::Mat& right_gray,
                           const cv::Rect2d& box_in_left, const MatchOptions& options,
                           const std::vector<cv::Rect2d>& hidden_in_left) {
  StereoMatch match;
  CV_Assert(left_gray.type() == CV_8UC1 && right_gray.type() == CV_8UC1);
  const cv::Rect2d image(0, 0, left_gray.cols, left_gray.rows);
  const double mx = box_in_left.width * std::max(0.0, options.margin_fraction);
  const double my = box_in_left.height * std::max(0.0, options.margin_fraction);
  const cv::Rect2d visible = cv::Rect2d(box_in_left.x - mx, box_in_left.y - my,
                                        box_in_left.width + 2 * mx, box_in_left.height + 2 * my) &
                             image;
  if (visible.width < 4 || visible.height < 4) {
    match.reason = "the box is (almost) outside the left image";
    return match;
  }
  const cv::Rect t(int(std::floor(visible.x)), int(std::floor(visible.y)),
                   std::max(4, int(std::lround(visible.width))),
                   std::max(4, int(std::lround(visible.height))));
  const cv::Rect templ = t & cv::Rect(0, 0, left_gray.cols, left_gray.rows);
  const double dmin = options.min_disparity_px;
  const double dmax =
      options.max_disparity_px > 0
          ? options.max_disparity_px
          : double(options.method == MatchMethod::kWholeBox ? templ.x : templ.x + templ.width);
  // Patches: the part of the box that lies further right than the disparity still shows in the
  // right image (an object cut off by the left image's left edge), each patch searches up to
  // its own x.
  const bool whole = options.method == MatchMethod::kWholeBox;
  if (dmax < dmin || (whole && options.max_disparity_px <= 0 && templ.x <= std::max(0.0, dmin))) {
    // At the left image's left edge an object lies further left in the right image.
    match.reason = "the object leaves the right image";
    return match;
  }

  double disparity = 0, row_offset = 0;
  if (options.method == MatchMethod::kWholeBox) {
    if (stddev_of(left_gray(templ)) < 1.0) {
      match.reason = "the box has no texture to match";
      return match;
    }
    const Peak peak = match_rect(left_gray, right_gray, templ, dmin, dmax, options.band_px,
                                 options.coarse_above_px);
    if (!peak.ok) {
      match.reason = peak.reason;
      match.score = peak.score;
      return match;
    }
    match.score = peak.score;
    if (peak.score < options.min_score) {
      match.reason = "no match above the score gate";
      // The search could not go as far left as wanted: the match may lie outside the image.
      if (options.max_disparity_px <= 0 || options.max_disparity_px > templ.x)
        match.reason += " (the object may leave the right image)";
      return match;
    }
    disparity = templ.x - peak.x_sub;
    row_offset = peak.y_sub - templ.y;
    match.disparity_paper_px = std::abs(double(templ.x - peak.x_int));
  } else {
    // The patch size comes from the whole box; where nearer objects hide much of it, smaller
    // patches (down to 7 px), overlapping by half, cover the strip that is left.
    const int grid = std::max(1, options.patch_grid);
    const double inner_w = templ.width * options.inner_fraction;
    const double inner_h = templ.height * options.inner_fraction;
    const cv::Rect inner(int(std::lround(templ.x + (templ.width - inner_w) / 2)),
                         int(std::lround(templ.y + (templ.height - inner_h) / 2)),
                         std::max(1, int(inner_w)), std::max(1, int(inner_h)));
    cv::Mat visible_mask(templ.size(), CV_8U, cv::Scalar(255));
    for (const cv::Rect2d& h : hidden_in_left) {
      const cv::Rect hr(int(std::floor(h.x)) - templ.x, int(std::floor(h.y)) - templ.y,
                        int(std::ceil(h.x + h.width)) - int(std::floor(h.x)),
                        int(std::ceil(h.y + h.height)) - int(std::floor(h.y)));
      const cv::Rect clipped = hr & cv::Rect(0, 0, templ.width, templ.height);
      if (clipped.area() > 0) visible_mask(clipped).setTo(0);
    }
    const int cells = std::max(1, std::min(grid, int(std::min(inner_w, inner_h) / 7)));
    int pw = std::max(7, int(inner_w / cells)), ph = std::max(7, int(inner_h / cells));
    std::vector<cv::Rect> patches;
    for (;;) {
      patches.clear();
      const bool full = pw * cells <= inner.width + 1 && hidden_in_left.empty();
      const int sx = full ? pw : std::max(3, pw / 2), sy = full ? ph : std::max(3, ph / 2);
      for (int y = inner.y; y + ph <= inner.y + inner.height + sy / 2; y += sy)
        for (int x = inner.x; x + pw <= inner.x + inner.width + sx / 2; x += sx) {
          const cv::Rect p = cv::Rect(x, y, pw, ph) & templ;
          if (p.width < 5 || p.height < 5) continue;
          const int seen = cv::countNonZero(visible_mask(p - templ.tl()));
          if (seen < p.area()) continue;  // a nearer object shows in it
          patches.push_back(p);
        }
      // Without hidden parts the box's own grid stands: small patches on a small box match
      // anywhere along the row.
      if (patches.size() >= 9 || hidden_in_left.empty() || (pw <= 7 && ph <= 7)) break;
      pw = std::max(7, pw * 2 / 3);
      ph = std::max(7, ph * 2 / 3);
    }
    // Each patch on its own over [lo, hi] (in parallel; the results are gathered in patch order,
    // so the outcome does not depend on the threads). range_end_hits: patches whose best score
    // lies on an end of the range, where the true match may lie beyond it. The left-right check
    // always searches the whole range: a patch that also fits some other stretch of the row is
    // rejected whether or not that stretch lies in [lo, hi].
    struct PatchResult {
      bool ok = false;
      double disparity = 0, score = 0, row = 0;
    };
    const int patch_coarse =
        options.patch_coarse_above_px > 0 ? options.patch_coarse_above_px : options.coarse_above_px;
    auto match_patches = [&](double lo, double hi, int* range_end_hits) {
      std::vector<PatchResult> results(patches.size());
      std::vector<uchar> at_end(patches.size(), 0);
      cv::parallel_for_(cv::Range(0, int(patches.size())), [&](const cv::Range& range) {
        for (int k = range.start; k < range.end; ++k) {
          const cv::Rect& p = patches[size_t(k)];
          if (stddev_of(left_gray(p)) < options.min_patch_stddev) continue;
          const double reach = std::min(hi, double(p.x));
          if (reach <= lo) continue;  // this patch leaves the right image
          const Peak peak =
              match_rect(left_gray, right_gray, p, lo, reach, options.band_px, patch_coarse);
          at_end[size_t(k)] = peak.at_range_end && (peak.ok || reach == hi);
          if (!peak.ok || peak.score < options.min_score) continue;
          if (options.left_right_check &&
              !back_match_agrees(left_gray, right_gray, p, peak.x_sub, dmin, dmax, options.band_px,
                                 1.0, patch_coarse))
            continue;
          results[size_t(k)] = {true, p.x - peak.x_sub, peak.score, peak.y_sub - p.y};
        }
      });
      *range_end_hits = cv::countNonZero(at_end);
      return results;
    };
    // The whole box's match, background and all, is near the object's disparity: the patches
    // search around it first rather than along the whole row (several times faster on wide
    // images). Where that range cuts off what a patch would find (its best score on an end of
    // the range: the background pulled the whole box far off, or a slanted object's near end),
    // all patches search the whole range.
    std::vector<PatchResult> results;
    bool narrowed = false;
    if (options.patch_range_from_box) {
      const Peak whole_peak = match_rect(left_gray, right_gray, templ, dmin, dmax, options.band_px,
                                         options.coarse_above_px);
      if (whole_peak.ok && whole_peak.score >= 0.3) {
        const double d = templ.x - whole_peak.x_sub;
        const double lo = std::max(dmin, 0.5 * d - 4), hi = std::min(dmax, 1.6 * d + 8);
        int range_end_hits = 0;
        if (hi > lo) results = match_patches(lo, hi, &range_end_hits);
        narrowed = hi > lo && range_end_hits == 0;
      }
    }
    if (!narrowed) {
      int unused = 0;
      results = match_patches(dmin, dmax, &unused);
    }
    match.patch_range_narrowed = narrowed;
    std::vector<double> disparities, scores, rows;
    std::vector<cv::Point2d> centres;
    for (size_t k = 0; k < patches.size(); ++k) {
      if (!results[k].ok) continue;
      const cv::Rect& p = patches[k];
      disparities.push_back(results[k].disparity);
      centres.emplace_back(p.x + 0.5 * p.width, p.y + 0.5 * p.height);
      scores.push_back(results[k].score);
      rows.push_back(results[k].row);
    }
    if (disparities.size() < 3) {
      match.reason = "too few patches of the box matched above the score gate";
      return match;
    }
    // The mode: the disparity with the most others within a tolerance; ties go to the nearer.
    size_t best = 0;
    int best_support = -1;
    for (size_t a = 0; a < disparities.size(); ++a) {
      const double tol = cluster_tolerance(disparities[a]);
      int support = 0;
      for (double d : disparities) support += std::abs(d - disparities[a]) <= tol;
      if (support > best_support ||
          (support == best_support && disparities[a] > disparities[best])) {
        best_support = support;
        best = a;
      }
    }
    const double tol = cluster_tolerance(disparities[best]);
    std::vector<double> in_d, in_s, in_r;
    for (size_t a = 0; a < disparities.size(); ++a)
      if (std::abs(disparities[a] - disparities[best]) <= tol) {
        in_d.push_back(disparities[a]);
        in_s.push_back(scores[a]);
        in_r.push_back(rows[a]);
      }
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      const size_t n = v.size();
      return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    };
    {
      // A car's or person's nearest parts are its visible surface (they touch the faces of its
      // bounding 3D box); the rest of the mode's cluster leans towards what shows behind it and
      // through its windows, hence an upper quantile, not the median.
      std::vector<double> v = in_d;
      std::sort(v.begin(), v.end());
      const double q = std::clamp(options.foreground_quantile, 0.0, 1.0);
      disparity = v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
    }
    // A slanted surface (the side of a car beside the rig) spreads its disparity over more than
    // one cluster's tolerance. A plane's disparity is affine in the image, and a vertical one's
    // (the sides and backs of vehicles, seen by a rig with a level axis) depends on u alone:
    // d = a u + c. The ground in front of the object (d growing with v) then does not fit it.
    // When the line explains clearly more patches than the mode's cluster, the object's
    // disparity is the line's median over the pixels the object covers in the visible part of
    // the box (median_over_slanted_object; also where the box lies beyond the right image's
    // edge).
    if (options.slanted_surfaces) {
      const auto plane = fit_slanted_disparity(centres, disparities, &cluster_tolerance);
      const int cluster = int(in_d.size());
      // Clearly slanted: the line explains clearly more patches than the cluster, and the
      // disparity changes across the box by a good part of itself (the depth by more than about
      // a third); mildly slanted objects keep the cluster's foreground quantile.
      const double spread = plane ? std::abs(plane->a) * templ.width : 0;
      if (plane && plane->inliers >= cluster + std::max(2, cluster / 4) &&
          spread >= options.slant_min_spread * disparity) {
        std::vector<double> fitted;
        constexpr int kColumns = 64, kRows = 16;
        for (int j = 0; j < kRows; ++j)
          for (int i = 0; i < kColumns; ++i) {
            const int x = int((i + 0.5) * templ.width / kColumns),
                      y = int((j + 0.5) * templ.height / kRows);
            if (!visible_mask.at<uchar>(y, x)) continue;
            fitted.push_back(plane->a * (templ.x + x) + plane->c);
          }
        if (!fitted.empty()) {
          disparity = median_over_slanted_object(std::move(fitted));
          in_s.clear();
          in_r.clear();
          for (size_t a = 0; a < disparities.size(); ++a)
            if (plane->inlier[a]) {
              in_s.push_back(scores[a]);
              in_r.push_back(rows[a]);
            }
          in_d.assign(size_t(plane->inliers), 0.0);
        }
      }
    }
    row_offset = median(in_r);
    match.score = median(in_s);
    match.patches_used = int(in_d.size());
    match.disparity_paper_px = std::abs(std::round(disparity));
  }
  if (!(disparity > 0)) {
    match.reason = "zero or negative disparity (the object is at infinity or the match is wrong)";
    return match;
  }
  match.disparity_px = disparity;
  match.row_offset_px = row_offset;
  match.box_in_right = cv::Rect2d(box_in_left.x - disparity, box_in_left.y + row_offset,
                                  box_in_left.width, box_in_left.height);
  match.matched = true;
  return match;
}

}  // namespace camruler::stereo
