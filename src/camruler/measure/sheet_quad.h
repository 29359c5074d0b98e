// A quadrilateral in the image: the outline of a sheet hypothesis, its four corners in pixels,
// clockwise as displayed (positive area in y-down coordinates) once normalised.
#pragma once

#include <opencv2/core.hpp>

#include <array>

namespace camruler::measure {

using ImageQuad = std::array<cv::Point2d, 4>;

// Signed area (shoelace): positive when the corners run clockwise as displayed.
double quad_signed_area(const ImageQuad& q);
bool quad_is_convex(const ImageQuad& q);
// Reverses the corner order when needed so that the signed area is positive.
ImageQuad clockwise(const ImageQuad& q);
cv::Point2d quad_centre(const ImageQuad& q);
// Largest distance from a corner of `a` to the nearest corner of `b` (numbering-independent).
double max_corner_distance(const ImageQuad& a, const ImageQuad& b);
double quad_diagonal(const ImageQuad& q);  // the longer diagonal, px
// True when the centre of either quad lies inside the other: two outlines of one sheet.
bool quads_overlap(const ImageQuad& a, const ImageQuad& b);
bool quad_inside_image(const ImageQuad& q, const cv::Size& size, double margin_px);

// A sheet hypothesis from one of the coarse searches, before its sides are fitted.
struct QuadCandidate {
  ImageQuad quad;    // full-resolution px, clockwise
  double prior = 0;  // the search's own plausibility, 0..1 (orders the candidates only)
};

}  // namespace camruler::measure
