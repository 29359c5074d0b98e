#include "camruler/stereo/ncc_matcher.h"

#include "camruler/stereo/slanted_disparity.h"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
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

std::optional<MatchMethod> parse_match_method(const std::string& name) {
  for (MatchMethod m : {MatchMethod::kWholeBox, MatchMethod::kPatches})
    if (name == match_method_name(m)) return m;
  return std::nullopt;
}

namespace {

double stddev_of(const cv::Mat& m) {
  cv::Scalar mean, sd;
  cv::meanStdDev(m, mean, sd);
  return sd[0];
}

double cluster_tolerance(double d) {
  return std::max(0.5, 0.04 * std::abs(d));
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// What one method found: the match's disparity and row offset, or (ok false) nothing, with the
// reason in the StereoMatch.
struct Measured {
  bool ok = false;
  double disparity = 0, row_offset = 0;
};

// The paper's match: the whole (grown) box as one template.
Measured match_whole_box(const cv::Mat& left_gray, const cv::Mat& right_gray, const cv::Rect& templ,
                         double dmin, double dmax, const MatchOptions& options,
                         StereoMatch& match) {
  if (stddev_of(left_gray(templ)) < 1.0) {
    match.reason = "the box has no texture to match";
    return {};
  }
  const BandPeak peak = find_in_band(left_gray, right_gray, templ, dmin, dmax, options.band_px,
                                     options.coarse_above_px);
  match.score = peak.score;
  if (!peak.ok) {
    match.reason = peak.reason;
    return {};
  }
  if (peak.score < options.min_score) {
    match.reason = "no match above the score gate";
    // The search could not go as far left as wanted: the match may lie outside the image.
    if (options.max_disparity_px <= 0 || options.max_disparity_px > templ.x)
      match.reason += " (the object may leave the right image)";
    return {};
  }
  match.disparity_paper_px = std::abs(double(templ.x - peak.x_int));
  return {true, templ.x - peak.x_sub, peak.y_sub - templ.y};
}

// 255 where the template shows this object, 0 where a nearer object's box covers it.
cv::Mat visible_part(const cv::Rect& templ, const std::vector<cv::Rect2d>& hidden_in_left) {
  cv::Mat visible(templ.size(), CV_8U, cv::Scalar(255));
  for (const cv::Rect2d& h : hidden_in_left) {
    const cv::Rect hr(int(std::floor(h.x)) - templ.x, int(std::floor(h.y)) - templ.y,
                      int(std::ceil(h.x + h.width)) - int(std::floor(h.x)),
                      int(std::ceil(h.y + h.height)) - int(std::floor(h.y)));
    const cv::Rect clipped = hr & cv::Rect(0, 0, templ.width, templ.height);
    if (clipped.area() > 0) visible(clipped).setTo(0);
  }
  return visible;
}

// A patch_grid x patch_grid grid over the central inner_fraction of the template, without the
// patches a nearer object shows in. The patch size comes from the whole box; where nearer
// objects hide much of it, smaller patches (down to 7 px), overlapping by half, cover the strip
// that is left.
std::vector<cv::Rect> lay_out_patches(const cv::Rect& templ, const cv::Mat& visible,
                                      bool any_hidden, const MatchOptions& options) {
  const int grid = std::max(1, options.patch_grid);
  const double inner_w = templ.width * options.inner_fraction;
  const double inner_h = templ.height * options.inner_fraction;
  const cv::Rect inner(int(std::lround(templ.x + (templ.width - inner_w) / 2)),
                       int(std::lround(templ.y + (templ.height - inner_h) / 2)),
                       std::max(1, int(inner_w)), std::max(1, int(inner_h)));
  // Cells per axis: a tall narrow box (a person, a bottle) gets one column of several patches,
  // not a single patch.
  const int cells_x = std::max(1, std::min(grid, int(inner_w / 7)));
  const int cells_y = std::max(1, std::min(grid, int(inner_h / 7)));
  int pw = std::max(7, int(inner_w / cells_x)), ph = std::max(7, int(inner_h / cells_y));
  std::vector<cv::Rect> patches;
  for (;;) {
    patches.clear();
    const bool full =
        pw * cells_x <= inner.width + 1 && ph * cells_y <= inner.height + 1 && !any_hidden;
    const int sx = full ? pw : std::max(3, pw / 2), sy = full ? ph : std::max(3, ph / 2);
    for (int y = inner.y; y + ph <= inner.y + inner.height + sy / 2; y += sy)
      for (int x = inner.x; x + pw <= inner.x + inner.width + sx / 2; x += sx) {
        const cv::Rect p = cv::Rect(x, y, pw, ph) & templ;
        if (p.width < 5 || p.height < 5) continue;
        const int seen = cv::countNonZero(visible(p - templ.tl()));
        if (seen < p.area()) continue;  // a nearer object shows in it
        patches.push_back(p);
      }
    // Without hidden parts the box's own grid stands: small patches on a small box match
    // anywhere along the row.
    if (patches.size() >= 9 || !any_hidden || (pw <= 7 && ph <= 7)) break;
    pw = std::max(7, pw * 2 / 3);
    ph = std::max(7, ph * 2 / 3);
  }
  return patches;
}

struct PatchMatch {
  bool ok = false;
  double disparity = 0, score = 0, row = 0;
};

// Each patch on its own over [lo, hi] (in parallel; the results are gathered in patch order, so
// the outcome does not depend on the threads). range_end_hits: patches whose best score lies on
// an end of the range, where the true match may lie beyond it. The left-right check always
// searches the whole range [dmin, dmax]: a patch that also fits some other stretch of the row is
// rejected whether or not that stretch lies in [lo, hi].
std::vector<PatchMatch> match_patch_set(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                        const std::vector<cv::Rect>& patches, double lo, double hi,
                                        double dmin, double dmax, const MatchOptions& options,
                                        int* range_end_hits) {
  const int coarse =
      options.patch_coarse_above_px > 0 ? options.patch_coarse_above_px : options.coarse_above_px;
  std::vector<PatchMatch> results(patches.size());
  std::vector<uchar> at_end(patches.size(), 0);
  cv::parallel_for_(cv::Range(0, int(patches.size())), [&](const cv::Range& range) {
    for (int k = range.start; k < range.end; ++k) {
      const cv::Rect& p = patches[size_t(k)];
      if (stddev_of(left_gray(p)) < options.min_patch_stddev) continue;
      const double reach = std::min(hi, double(p.x));
      if (reach <= lo) continue;  // this patch leaves the right image
      const BandPeak peak =
          find_in_band(left_gray, right_gray, p, lo, reach, options.band_px, coarse);
      at_end[size_t(k)] = peak.at_range_end && (peak.ok || reach == hi);
      if (!peak.ok || peak.score < options.min_score) continue;
      if (options.left_right_check && !back_match_agrees(left_gray, right_gray, p, peak.x_sub, dmin,
                                                         dmax, options.band_px, 1.0, coarse))
        continue;
      results[size_t(k)] = {true, p.x - peak.x_sub, peak.score, peak.y_sub - p.y};
    }
  });
  *range_end_hits = cv::countNonZero(at_end);
  return results;
}

// The whole box's match, background and all, is near the object's disparity: the patches
// search around it first rather than along the whole row (several times faster on wide
// images). Where that range cuts off what a patch would find (its best score on an end of the
// range: the background pulled the whole box far off, or a slanted object's near end), all
// patches search the whole range.
std::vector<PatchMatch> match_patches_near_box(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                               const cv::Rect& templ,
                                               const std::vector<cv::Rect>& patches, double dmin,
                                               double dmax, const MatchOptions& options,
                                               bool* narrowed) {
  *narrowed = false;
  std::vector<PatchMatch> results;
  if (options.patch_range_from_box) {
    const BandPeak whole = find_in_band(left_gray, right_gray, templ, dmin, dmax, options.band_px,
                                        options.coarse_above_px);
    if (whole.ok && whole.score >= 0.3) {
      const double d = templ.x - whole.x_sub;
      const double lo = std::max(dmin, 0.5 * d - 4), hi = std::min(dmax, 1.6 * d + 8);
      int range_end_hits = 0;
      if (hi > lo)
        results = match_patch_set(left_gray, right_gray, patches, lo, hi, dmin, dmax, options,
                                  &range_end_hits);
      *narrowed = hi > lo && range_end_hits == 0;
    }
  }
  if (!*narrowed) {
    int unused = 0;
    results =
        match_patch_set(left_gray, right_gray, patches, dmin, dmax, dmin, dmax, options, &unused);
  }
  return results;
}

// The object's disparity from its patches' matches: the foreground of the mode's cluster, or,
// for a clearly slanted surface, the fitted line's median over the object (slanted_disparity.h).
Measured disparity_from_patches(const std::vector<cv::Rect>& patches,
                                const std::vector<PatchMatch>& results, const cv::Rect& templ,
                                const cv::Mat& visible, const MatchOptions& options,
                                StereoMatch& match) {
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
  if (patches.empty()) {
    match.reason = "no patch fits in the part of the box that shows";
    return {};
  }
  if (disparities.size() < 3) {
    match.reason = "too few patches matched: " + std::to_string(disparities.size()) + " of " +
                   std::to_string(patches.size()) +
                   " (each must pass the score gate and the left-right check)";
    return {};
  }
  // The mode: the disparity with the most others within a tolerance; ties go to the nearer.
  size_t best = 0;
  int best_support = -1;
  for (size_t a = 0; a < disparities.size(); ++a) {
    const double tol = cluster_tolerance(disparities[a]);
    int support = 0;
    for (double d : disparities) support += std::abs(d - disparities[a]) <= tol;
    if (support > best_support || (support == best_support && disparities[a] > disparities[best])) {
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
  // A car's or person's nearest parts are its visible surface (they touch the faces of its
  // bounding 3D box); the rest of the mode's cluster leans towards what shows behind it and
  // through its windows, hence an upper quantile, not the median.
  double disparity = 0;
  {
    std::vector<double> v = in_d;
    std::sort(v.begin(), v.end());
    const double q = std::clamp(options.foreground_quantile, 0.0, 1.0);
    disparity = v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
  }
  int used = int(in_d.size());
  // A slanted surface (the side of a car beside the rig) spreads its disparity over more than
  // one cluster's tolerance; a vertical plane's is d = a u + c, and the ground in front of the
  // object (d growing with the row) does not fit it. When the line explains clearly more
  // patches than the mode's cluster, the object's disparity is the line's median over the
  // pixels the object covers in the visible part of the box (also where the box lies beyond
  // the right image's edge).
  if (options.slanted_surfaces) {
    const auto line = fit_disparity_line(centres, disparities, &cluster_tolerance);
    const int cluster = int(in_d.size());
    // Clearly slanted: the line explains clearly more patches than the cluster, and the
    // disparity changes across the box by a good part of itself (the depth by more than about
    // a third); mildly slanted objects keep the cluster's foreground quantile.
    const double spread = line ? std::abs(line->a) * templ.width : 0;
    if (line && line->inliers >= cluster + std::max(2, cluster / 4) &&
        spread >= options.slant_min_spread * disparity) {
      std::vector<double> fitted;
      constexpr int kColumns = 64, kRows = 16;
      for (int j = 0; j < kRows; ++j)
        for (int i = 0; i < kColumns; ++i) {
          const int x = int((i + 0.5) * templ.width / kColumns),
                    y = int((j + 0.5) * templ.height / kRows);
          if (!visible.at<uchar>(y, x)) continue;
          fitted.push_back(line->a * (templ.x + x) + line->c);
        }
      if (!fitted.empty()) {
        disparity = median_over_slanted_object(std::move(fitted));
        in_s.clear();
        in_r.clear();
        for (size_t a = 0; a < disparities.size(); ++a)
          if (line->inlier[a]) {
            in_s.push_back(scores[a]);
            in_r.push_back(rows[a]);
          }
        used = line->inliers;
      }
    }
  }
  match.score = median_of(in_s);
  match.patches_used = used;
  match.disparity_paper_px = std::abs(std::round(disparity));
  return {true, disparity, median_of(in_r)};
}

Measured match_patches(const cv::Mat& left_gray, const cv::Mat& right_gray, const cv::Rect& templ,
                       double dmin, double dmax, const MatchOptions& options,
                       const std::vector<cv::Rect2d>& hidden_in_left, StereoMatch& match) {
  const cv::Mat visible = visible_part(templ, hidden_in_left);
  const std::vector<cv::Rect> patches =
      lay_out_patches(templ, visible, !hidden_in_left.empty(), options);
  bool narrowed = false;
  const std::vector<PatchMatch> results =
      match_patches_near_box(left_gray, right_gray, templ, patches, dmin, dmax, options, &narrowed);
  match.patch_range_narrowed = narrowed;
  return disparity_from_patches(patches, results, templ, visible, options, match);
}

// The whole box as a fallback for the patches, with their left-right check: its match, searched
// back in the left image, must return to the box within 1 px.
Measured match_whole_box_checked(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                 const cv::Rect& templ, double dmin, double dmax,
                                 const MatchOptions& options, StereoMatch& match) {
  const Measured m = match_whole_box(left_gray, right_gray, templ, dmin, dmax, options, match);
  if (!m.ok || !options.left_right_check) return m;
  if (back_match_agrees(left_gray, right_gray, templ, templ.x - m.disparity, dmin, dmax,
                        options.band_px, 1.0, options.coarse_above_px))
    return m;
  match.reason = "the whole box's match does not lead back to it (left-right check)";
  return {};
}

// The whole box on both images smoothed over the rows it is searched in (the box's rows and
// the band, and the blur's reach).
Measured match_whole_box_smoothed(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                  const cv::Rect& templ, double dmin, double dmax,
                                  const MatchOptions& options, StereoMatch& match) {
  const double sigma = options.fallback_smoothing_sigma;
  const int reach = options.band_px + int(std::ceil(3 * sigma)) + 1;
  const int y0 = std::max(0, templ.y - reach);
  const int y1 = std::min(left_gray.rows, templ.y + templ.height + reach);
  const cv::Rect rows(0, y0, left_gray.cols, y1 - y0);
  cv::Mat left_smooth, right_smooth;
  cv::GaussianBlur(left_gray(rows), left_smooth, cv::Size(), sigma);
  cv::GaussianBlur(right_gray(rows), right_smooth, cv::Size(), sigma);
  return match_whole_box_checked(left_smooth, right_smooth, templ - cv::Point(0, y0), dmin, dmax,
                                 options, match);
}

// kPatches, and when too few patches match, the whole box (see whole_box_fallback).
Measured match_patches_or_box(const cv::Mat& left_gray, const cv::Mat& right_gray,
                              const cv::Rect& templ, double dmin, double dmax,
                              const MatchOptions& options,
                              const std::vector<cv::Rect2d>& hidden_in_left, StereoMatch& match) {
  const Measured patches =
      match_patches(left_gray, right_gray, templ, dmin, dmax, options, hidden_in_left, match);
  if (patches.ok || !options.whole_box_fallback) return patches;
  // Where nearer boxes hide part of this one, the whole box would measure them.
  const cv::Rect2d templ_area(templ);
  for (const cv::Rect2d& h : hidden_in_left)
    if ((h & templ_area).area() > 0) {
      match.reason = "occluded by the boxes in front of it: " + match.reason;
      return patches;
    }
  const std::string why_patches = match.reason;
  // The whole box searches only where all of it would still show in the right image.
  const double box_dmax = options.max_disparity_px > 0 ? dmax : double(templ.x);
  if (box_dmax < dmin) return patches;
  StereoMatch box;
  Measured m = match_whole_box_checked(left_gray, right_gray, templ, dmin, box_dmax, options, box);
  std::string by = "box (" + why_patches + ")";
  if (!m.ok && options.fallback_smoothing_sigma > 0) {
    box = StereoMatch{};
    m = match_whole_box_smoothed(left_gray, right_gray, templ, dmin, box_dmax, options, box);
    by = "box on smoothed images (" + why_patches + ")";
  }
  box.patch_range_narrowed = match.patch_range_narrowed;
  if (!m.ok) {
    match.reason = why_patches + "; the whole box did not match either: " + box.reason;
    return m;
  }
  match = box;
  match.matched_by = by;
  return m;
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

  const Measured m = whole
                         ? match_whole_box(left_gray, right_gray, templ, dmin, dmax, options, match)
                         : match_patches_or_box(left_gray, right_gray, templ, dmin, dmax, options,
                                                hidden_in_left, match);
  if (!m.ok) return match;
  if (match.matched_by.empty()) match.matched_by = whole ? "box" : "patches";
  if (!(m.disparity > 0)) {
    match.reason = "zero or negative disparity (the object is at infinity or the match is wrong)";
    return match;
  }
  match.disparity_px = m.disparity;
  match.row_offset_px = m.row_offset;
  match.box_in_right = cv::Rect2d(box_in_left.x - m.disparity, box_in_left.y + m.row_offset,
                                  box_in_left.width, box_in_left.height);
  match.matched = true;
  return match;
}

}  // namespace camruler::stereo
