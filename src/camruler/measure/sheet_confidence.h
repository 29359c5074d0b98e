// The confidence that a fitted sheet's corners are right, 0..1, from evidence that does not depend
// on the resolution the detector runs at (the same photo decoded at full or reduced size gets the
// same confidence, up to sampling noise).
//
// It is the product of four terms, each 1 when the evidence is clean:
// - support: each side is a straight edge over enough of its length and spread along it
//   (fraction of sampled positions whose edge point lies on the fitted line, and the extent of
//   those points along the side). Objects across a side or a covered corner lower it; a side that
//   is table texture or an object's outline rarely keeps a clean line over the whole side. A side
//   completed from the reference's shape (sheet_hidden_side.h) counts by its visible stub, and
//   caps the term below 1.
// - straightness: the RMS distance of the edge points to their line, in pixels (the edge's own
//   sharpness, a fraction of a pixel for paper at any resolution; in proportion to the inlier band
//   where the photo was smoothed against grain), and how far the sides bow
//   (lens distortion) relative to the sheet's diagonal, which moves the line intersections.
// - contrast: every side is a step of the same sign (paper brighter than what lies beyond it) and
//   of a comparable height; the paper just inside each side is of a comparable brightness; what
//   lies beyond the four sides (the table) is of one chromaticity, so that a coloured object's
//   edge is not taken for a side.
// - shape: the quadrilateral is the reference rectangle seen by a camera of plausible focal
//   length (core/rectangle_in_perspective.h). Object edges or shadows taken for a side change
//   the proportions.
// The detector multiplies in a fifth, rivals: a hypothesis inside a well-fitting larger one is
// most likely an object on the sheet, and a rival with different corners that is nearly as good
// means the corners are not known.
#pragma once

#include "camruler/core/rectangle_in_perspective.h"
#include "camruler/measure/sheet_side_fit.h"

namespace camruler::measure {

struct SheetConfidenceTerms {
  double support = 0;
  double straightness = 0;
  double contrast = 0;
  double shape = 0;
  double product() const { return support * straightness * contrast * shape; }
};

SheetConfidenceTerms sheet_confidence(const QuadFit& fit, const RectangleInPerspective& shape);

// Factor for the best hypothesis given the confidence of its best rival (another outline, with
// corners elsewhere, of what may be the same sheet): 1 with no close rival, falling to 0 when
// the rival is as good.
double ambiguity_factor(double best_confidence, double rival_confidence);

// Factor for a hypothesis that lies inside another one of the given confidence: 1 when nothing
// plausible encloses it, 0 when a well-fitting sheet does. `object_like`: its interior differs in
// colour from the enclosing one's, so that a less certain enclosing sheet already explains it.
double nesting_factor(double enclosing_confidence, bool object_like);

}  // namespace camruler::measure
