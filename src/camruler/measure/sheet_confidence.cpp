#include "camruler/measure/sheet_confidence.h"

#include <algorithm>
#include <cmath>

namespace camruler::measure {
namespace {

// 0 below lo, 1 above hi, linear in between.
double ramp(double x, double lo, double hi) {
  return std::clamp((x - lo) / (hi - lo), 0.0, 1.0);
}

// A quadrilateral with one side completed from the reference's shape (sheet_hidden_side.h) is
// at most this sure: its hidden corner is where the model puts it, not where an edge was seen.
constexpr double kCompletedSideTrust = 0.8;

double gaussian(double x, double sigma) {
  return std::exp(-0.5 * (x / sigma) * (x / sigma));
}

}  // namespace

SheetConfidenceTerms sheet_confidence(const QuadFit& fit, const RectangleInPerspective& shape) {
  SheetConfidenceTerms t;
  double support = 1, contrast_min = 1e9, contrast_max = 0, inside_min = 1e9, inside_max = 0;
  double completion = 1;
  for (const SideSupport& s : fit.sides) {
    if (s.completed_from_shape) {
      // Its stub must be a clean edge; the side rests on the model, so it is trusted less.
      support *= ramp(s.support(), 0.7, 0.9);
      completion = kCompletedSideTrust;
    } else {
      // A side is known well from a third of its length if that third is spread along it.
      support *= ramp(s.support(), 0.15, 0.45) * ramp(s.span, 0.35, 0.7);
    }
    contrast_min = std::min(contrast_min, s.contrast);
    contrast_max = std::max(contrast_max, s.contrast);
    inside_min = std::min(inside_min, s.inside_luma);
    inside_max = std::max(inside_max, s.inside_luma);
  }
  t.support = std::pow(support, 0.25) * ramp(fit.inlier_fraction, 0.3, 0.6) * completion;
  double bow = 0;
  for (const SideSupport& s : fit.sides) bow = std::max(bow, s.bow_px);
  const double diagonal = quad_diagonal(fit.quad);
  // The scatter expected of a sharp edge grows with the band its points were accepted in.
  const double band = fit.inlier_band_px;
  t.straightness = gaussian(std::max(0.0, fit.rms_px - 0.35 * band), 0.6 * band) *
                   (1.0 - ramp(bow / diagonal, 0.003, 0.008));
  const double step_balance = contrast_max > 0 ? std::max(0.0, contrast_min) / contrast_max : 0.0;
  const double paper_balance = inside_max > 0 ? inside_min / inside_max : 0.0;
  double outside_spread = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      outside_spread = std::max(outside_spread, cv::norm(fit.sides[i].outside_chromaticity -
                                                         fit.sides[j].outside_chromaticity));
  t.contrast = ramp(step_balance, 0.02, 0.12) * ramp(paper_balance, 0.15, 0.35) *
               (1.0 - ramp(outside_spread, 0.05, 0.12));
  t.shape = gaussian(shape.error, 0.035);
  return t;
}

double ambiguity_factor(double best_confidence, double rival_confidence) {
  if (best_confidence <= 0) return 0;
  return ramp(1.0 - rival_confidence / best_confidence, 0.0, 0.25);
}

double nesting_factor(double enclosing_confidence, bool object_like) {
  return object_like ? 1.0 - ramp(enclosing_confidence, 0.2, 0.5)
                     : 1.0 - ramp(enclosing_confidence, 0.5, 0.8);
}

}  // namespace camruler::measure
