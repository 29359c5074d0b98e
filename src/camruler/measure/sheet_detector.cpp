#include "camruler/measure/sheet_detector.h"

#include "camruler/measure/sheet_confidence.h"
#include "camruler/measure/sheet_hidden_side.h"
#include "camruler/measure/sheet_line_candidates.h"
#include "camruler/measure/sheet_noise.h"
#include "camruler/measure/sheet_orientation.h"
#include "camruler/measure/sheet_outline_margin.h"
#include "camruler/measure/sheet_region_candidates.h"
#include "camruler/measure/sheet_side_fit.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace camruler::measure {
namespace {

// Two outlines of one sheet: corners within this fraction of the sheet's diagonal.
constexpr double kSameSheet = 0.01;
// Nested outlines whose confidences are both above this are tested for a margin of table.
constexpr double kMarginWorthTesting = 0.2;
// Hypotheses refined on the full image, at most (each costs a few thousand edge profiles).
constexpr size_t kMaxRefined = 24;
// Another sheet's paper is at least this bright relative to the best one's, and its chromaticity
// at most this far from it (the light's colour varies a little across a photo).
constexpr double kOtherSheetMinLuma = 0.6;
constexpr double kOtherSheetMaxColourDifference = 0.06;

// The coarse hypotheses of all searches, best prior first, without near-duplicates.
std::vector<QuadCandidate> coarse_candidates(const cv::Mat& small, double to_full) {
  std::vector<QuadCandidate> all = bright_region_candidates(small, to_full);
  for (auto& c : edge_region_candidates(small, to_full)) all.push_back(c);
  // By their sides alone: the outlines of a sheet in plain view.
  for (auto& c : line_candidates(small, to_full, 0.0)) all.push_back(c);
  std::stable_sort(all.begin(), all.end(), [](const QuadCandidate& a, const QuadCandidate& b) {
    return a.prior > b.prior;
  });
  std::vector<QuadCandidate> kept;
  for (const QuadCandidate& c : all) {
    if (kept.size() >= kMaxRefined) break;
    const double tolerance = 0.01 * quad_diagonal(c.quad);
    const bool duplicate = std::any_of(kept.begin(), kept.end(), [&](const QuadCandidate& k) {
      return max_corner_distance(c.quad, k.quad) < tolerance;
    });
    if (!duplicate) kept.push_back(c);
  }
  return kept;
}

// Line hypotheses from half the coarse scale that are not already among `known`.
std::vector<QuadCandidate> coarser_line_candidates(const cv::Mat& small, double to_full,
                                                   double aspect,
                                                   const std::vector<QuadCandidate>& known) {
  std::vector<QuadCandidate> out;
  for (const QuadCandidate& c : line_candidates(small, to_full, aspect, 0.5)) {
    const double tolerance = 0.01 * quad_diagonal(c.quad);
    const bool duplicate = std::any_of(known.begin(), known.end(), [&](const QuadCandidate& k) {
      return max_corner_distance(c.quad, k.quad) < tolerance;
    });
    if (!duplicate) out.push_back(c);
  }
  return out;
}

// What the inside of a quad looks like, over a grid clear of its sides: the median chroma
// ((max - min) / max of B, G, R; paper is close to neutral, most objects that could pass for a
// sheet are not), the median luma and chromaticity.
struct Interior {
  double chroma = 1.0;
  double luma = 0;
  cv::Vec3d chromaticity{1.0 / 3, 1.0 / 3, 1.0 / 3};  // B, G, R over their sum, medians
};

Interior interior_of(const cv::Mat& bgr, const ImageQuad& quad) {
  const ImageQuad unit{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  const auto image_from_unit = PlaneHomography::from_points(unit, quad);
  if (!image_from_unit) return {};
  std::vector<double> chroma, luma;
  std::array<std::vector<double>, 3> channels;
  constexpr int kGrid = 12;
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j) {
      const cv::Point2d p = (*image_from_unit)(
          cv::Point2d(0.1 + 0.8 * (i + 0.5) / kGrid, 0.1 + 0.8 * (j + 0.5) / kGrid));
      const int x = int(p.x), y = int(p.y);
      if (x < 0 || y < 0 || x >= bgr.cols || y >= bgr.rows) continue;
      const cv::Vec3b v = bgr.at<cv::Vec3b>(y, x);
      const int hi = std::max({v[0], v[1], v[2]}), lo = std::min({v[0], v[1], v[2]});
      chroma.push_back(double(hi - lo) / std::max(hi, 1));
      luma.push_back(0.114 * v[0] + 0.587 * v[1] + 0.299 * v[2]);
      const double sum = v[0] + v[1] + v[2] + 3.0;
      for (int c = 0; c < 3; ++c) channels[c].push_back((v[c] + 1.0) / sum);
    }
  if (chroma.empty()) return {};
  auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  return {median(chroma),
          median(luma),
          {median(channels[0]), median(channels[1]), median(channels[2])}};
}

struct Evaluated {
  SheetDetection det;
  Interior interior;
};

// A second confident outline beside the best one is another sheet only if it is the same kind
// of paper under the same light: a dim coloured panel or a dark card whose outline happens to
// have the reference's proportions is not (it is an object beside the sheet).
bool looks_like_same_paper(const Interior& other, const Interior& best) {
  return other.luma >= kOtherSheetMinLuma * best.luma &&
         cv::norm(other.chromaticity - best.chromaticity) <= kOtherSheetMaxColourDifference;
}

std::optional<SheetDetection> detection_from_fit(const QuadFit& fit, const ReferenceSpec& ref,
                                                 const cv::Size& image_size) {
  auto oriented = orient_sheet(fit.quad, ref.aspect(), image_size);
  if (!oriented) return std::nullopt;
  SheetDetection det;
  det.corners_in_image = oriented->corners;
  det.focal_px = oriented->focal_px;
  det.edge_rms_px = fit.rms_px;
  det.edge_inlier_fraction = fit.inlier_fraction;
  const ImageQuad sheet_mm{
      {{0, 0}, {ref.short_mm, 0}, {ref.short_mm, ref.long_mm}, {0, ref.long_mm}}};
  auto H = PlaneHomography::from_points(oriented->corners, sheet_mm);
  if (!H) return std::nullopt;
  det.sheet_from_image = *H;
  const cv::Point2d d = oriented->corners[3] - oriented->corners[0];
  det.landscape_in_image = std::abs(d.x) > std::abs(d.y);
  const SheetConfidenceTerms terms = sheet_confidence(fit, oriented->fit);
  det.confidence = std::clamp(terms.product(), 0.0, 1.0);
  det.confidence_terms = {terms.support, terms.straightness, terms.contrast, terms.shape, 1.0};
  return det;
}

// The sides of a fit that may be hidden under an object, to be completed from the other three
// (sheet_hidden_side.h): every side when the fit failed; else, when it is not sure, the side of
// least support and the one beyond which lies what differs most from the table beyond the others
// (an object's edge taken for the side).
std::vector<int> sides_to_complete(const std::optional<QuadFit>& fit, double confidence,
                                   double gate) {
  if (!fit) return {0, 1, 2, 3};
  if (confidence >= gate) return {};
  int weakest = 0, odd = 0;
  double odd_distance = -1;
  for (int k = 0; k < 4; ++k) {
    if (fit->sides[k].support() < fit->sides[weakest].support()) weakest = k;
    double nearest = 1e9;
    for (int j = 0; j < 4; ++j)
      if (j != k)
        nearest = std::min(nearest, cv::norm(fit->sides[k].outside_chromaticity -
                                             fit->sides[j].outside_chromaticity));
    if (nearest > odd_distance) odd_distance = nearest, odd = k;
  }
  if (odd == weakest) return {weakest};
  return {weakest, odd};
}

// What one coarse hypothesis gave: its four-side fit, and the detection from it.
struct CandidateFit {
  std::optional<QuadFit> fit;
  std::optional<SheetDetection> det;
};

// Fits and scores one hypothesis.
CandidateFit evaluate_candidate(const cv::Mat& gray, const cv::Mat& bgr, const QuadCandidate& c,
                                const ReferenceSpec& ref, double search, double blur_sigma_px) {
  CandidateFit out;
  out.fit = fit_quad_sides(gray, bgr, c.quad, search, blur_sigma_px);
  if (out.fit) out.det = detection_from_fit(*out.fit, ref, gray.size());
  return out;
}

// The better of a hypothesis's detection and those with one of its sides completed as hidden
// under an object (sheet_hidden_side.h).
std::optional<SheetDetection> completed_candidate(const cv::Mat& gray, const cv::Mat& bgr,
                                                  const QuadCandidate& c, const CandidateFit& cf,
                                                  const ReferenceSpec& ref, double search,
                                                  double blur_sigma_px, double gate) {
  std::optional<SheetDetection> best = cf.det;
  for (int k : sides_to_complete(cf.fit, cf.det ? cf.det->confidence : 0.0, gate)) {
    auto three = fit_quad_sides_but_one(gray, bgr, c.quad, k, search, blur_sigma_px);
    if (!three) continue;
    auto full =
        complete_hidden_side(gray, bgr, *three, k, ref.aspect(), gray.size(), blur_sigma_px);
    if (!full) continue;
    auto det = detection_from_fit(*full, ref, gray.size());
    if (det && (!best || det->confidence > best->confidence)) best = det;
  }
  return best;
}

bool same_sheet(const SheetDetection& a, const SheetDetection& b) {
  const double diag = quad_diagonal(a.corners_in_image);
  return max_corner_distance(a.corners_in_image, b.corners_in_image) < kSameSheet * diag;
}

// True when all corners of `inner` lie inside `outer` (grown by 1 % of its diagonal): `inner` may
// be an object on the sheet `outer` whose own edges, or edges it shares with the sheet, look
// like a sheet's sides.
bool nested_in(const SheetDetection& inner, const SheetDetection& outer) {
  const std::vector<cv::Point2f> poly(outer.corners_in_image.begin(), outer.corners_in_image.end());
  const double margin = 0.01 * quad_diagonal(outer.corners_in_image);
  return std::all_of(inner.corners_in_image.begin(), inner.corners_in_image.end(),
                     [&](const cv::Point2d& p) {
                       return cv::pointPolygonTest(poly, cv::Point2f(p), true) >= -margin;
                     });
}

// Two outlines that overlap with their corners elsewhere cannot both be the sheet.
// - One nested in another that fits too: the inner one is most likely an object lying on the
//   sheet (paper does not lie on paper-coloured rectangles), so it loses in proportion to how
//   well the outer one fits.
// - Otherwise the best loses by its best rival: two different outlines that both fit well mean
//   the corners are not known.
// - An outer outline whose extra margin over the inner one is table (sheet_outline_margin.h) is
//   not the sheet at all.
void resolve_rivals(std::vector<Evaluated>& evaluated, const cv::Mat& small_luma, double scale) {
  std::vector<double> factor(evaluated.size(), 1.0);
  for (size_t i = 0; i < evaluated.size(); ++i)
    for (size_t j = 0; j < evaluated.size(); ++j) {
      const Evaluated &inner = evaluated[i], &outer = evaluated[j];
      if (i == j || same_sheet(inner.det, outer.det) || !nested_in(inner.det, outer.det)) continue;
      // The margin test costs a few image passes: only where the outcome can change (an outline
      // this unsure neither suppresses another nor is accepted).
      if (inner.det.confidence > kMarginWorthTesting &&
          outer.det.confidence > kMarginWorthTesting &&
          margin_is_table(small_luma, scale, inner.det.corners_in_image,
                          outer.det.corners_in_image)) {
        factor[j] = 0;
        continue;
      }
      // An inner outline more coloured than the outer one's interior is an object on the sheet.
      const bool object_like = inner.interior.chroma > outer.interior.chroma + 0.08;
      factor[i] = std::min(factor[i], nesting_factor(outer.det.confidence, object_like));
    }
  for (size_t i = 0; i < evaluated.size(); ++i) {
    evaluated[i].det.confidence *= factor[i];
    evaluated[i].det.confidence_terms[4] = factor[i];
  }
  std::stable_sort(evaluated.begin(), evaluated.end(), [](const Evaluated& a, const Evaluated& b) {
    return a.det.confidence > b.det.confidence;
  });
  if (evaluated.empty()) return;
  SheetDetection& best = evaluated.front().det;
  double rival = 0;
  for (size_t i = 1; i < evaluated.size(); ++i) {
    const SheetDetection& e = evaluated[i].det;
    // Outlines nested either way were weighed above.
    if (!same_sheet(best, e) && !nested_in(e, best) && !nested_in(best, e) &&
        quads_overlap(best.corners_in_image, e.corners_in_image))
      rival = std::max(rival, e.confidence);
  }
  const double ambiguity = ambiguity_factor(best.confidence, rival);
  best.confidence_terms[4] *= ambiguity;
  best.confidence *= ambiguity;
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
    small = bgr.clone();

  // Grain in dim light makes edges of its own: both searches run on images smoothed to match.
  cv::Mat gray = luma_image(bgr);
  const double noise = luma_noise(gray);
  const double blur_sigma = noise_blur_sigma(noise, 1.0);
  gray = smooth_against_noise(gray, noise, 1.0);
  if (const double sigma = noise_blur_sigma(noise, scale); sigma > 0)
    cv::GaussianBlur(small, small, cv::Size(0, 0), sigma);
  std::vector<QuadCandidate> candidates = coarse_candidates(small, 1.0 / scale);
  const double search = std::max(6.0, 4.0 / scale);
  std::vector<CandidateFit> fits;
  bool any_confident = false;
  for (const QuadCandidate& c : candidates) {
    fits.push_back(evaluate_candidate(gray, bgr, c, options.reference, search, blur_sigma));
    any_confident |= fits.back().det && fits.back().det->confidence >= options.min_confidence;
  }
  // Only when no hypothesis is sure: lines at half the scale, where a faint edge on a finely
  // textured table or one broken by shadows and objects stands out (a sheet in plain view needs
  // none, and the coarser lines add outlines over textured table that could rival it).
  if (!any_confident)
    for (const QuadCandidate& c :
         coarser_line_candidates(small, 1.0 / scale, options.reference.aspect(), candidates)) {
      candidates.push_back(c);
      fits.push_back(evaluate_candidate(gray, bgr, c, options.reference, search, blur_sigma));
      any_confident |= fits.back().det && fits.back().det->confidence >= options.min_confidence;
    }
  // Only when no hypothesis is sure: a side may be under an object (the completion costs more
  // than the fit, and a sheet in plain view needs none).
  if (!any_confident)
    for (size_t i = 0; i < candidates.size(); ++i)
      fits[i].det = completed_candidate(gray, bgr, candidates[i], fits[i], options.reference,
                                        search, blur_sigma, options.min_confidence);
  std::vector<Evaluated> evaluated;
  for (const CandidateFit& f : fits)
    if (f.det) evaluated.push_back({*f.det, interior_of(bgr, f.det->corners_in_image)});
  cv::Mat small_luma;
  cv::cvtColor(small, small_luma, cv::COLOR_BGR2GRAY);
  resolve_rivals(evaluated, small_luma, scale);
  // Distinct sheets: hypotheses that do not overlap a better one.
  std::vector<const Evaluated*> found;
  for (const Evaluated& ev : evaluated) {
    const bool overlaps = std::any_of(found.begin(), found.end(), [&](const Evaluated* f) {
      return quads_overlap(ev.det.corners_in_image, f->det.corners_in_image);
    });
    if (!overlaps) found.push_back(&ev);
  }
  if (found.empty()) {
    report.failure = SheetFailure::kNotFound;
    report.reason = "no " + options.reference.name +
                    " sheet found: make sure the whole sheet is in the photo, with its edges "
                    "visible against the table, and not mostly covered";
    return report;
  }
  const SheetDetection& best = found.front()->det;
  report.best_candidate = best;
  const int confident = int(std::count_if(found.begin(), found.end(), [&](const Evaluated* s) {
    return s->det.confidence >= options.min_confidence &&
           (s == found.front() || looks_like_same_paper(s->interior, found.front()->interior));
  }));
  if (confident >= 2) {
    report.failure = SheetFailure::kMultiple;
    report.reason = "two or more reference sheets found: leave exactly one in the photo";
    return report;
  }
  if (!quad_inside_image(best.corners_in_image, bgr.size(), 2.0)) {
    report.failure = SheetFailure::kPartial;
    report.reason =
        "the sheet is cut off by the edge of the photo: step back or zoom out so that "
        "all four corners are in view";
    return report;
  }
  if (best.confidence < options.min_confidence) {
    report.failure = SheetFailure::kLowConfidence;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f", best.confidence);
    report.reason = std::string("the sheet was found only with confidence ") + buf +
                    ", below the gate: photograph it flatter, better lit and less covered";
    return report;
  }
  report.sheet = best;
  report.failure = SheetFailure::kNone;
  return report;
}

}  // namespace camruler::measure
