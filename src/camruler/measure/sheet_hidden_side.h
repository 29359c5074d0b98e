// A sheet side mostly under an object (a box lying across a side and a corner): the other three
// sides are fitted as usual, and the hidden one is the line through the visible corner at one of
// its ends whose direction makes the quadrilateral the reference rectangle in perspective
// (core/rectangle_in_perspective.h). It is accepted only when the photo agrees:
// - the corner is where an adjacent side's edge ends, and a stub of the hidden side leaves it in
//   that direction (the short visible piece of paper edge beside the corner);
// - the rest of the side is covered: along it the image is neither paper on both sides (the line
//   would run through bare paper) nor table on both sides (it would run over bare table).
//
//   auto three = fit_quad_sides_but_one(gray, bgr, coarse, k, 8.0);
//   if (three) if (auto full = complete_hidden_side(gray, *three, k, 297.0 / 210, size)) ...
#pragma once

#include "camruler/measure/sheet_side_fit.h"

#include <opencv2/core.hpp>

#include <optional>

namespace camruler::measure {

// `three`: a fit whose side `hidden_side` has no support (fit_quad_sides_but_one). `aspect` >= 1.
// The completed side's SideSupport describes its stub (samples, inliers, contrast, colour) and
// has `completed_from_shape` set. nullopt when the three sides are not clean, no corner is
// visible, or the photo disagrees with the completed side.
std::optional<QuadFit> complete_hidden_side(const cv::Mat& gray, const cv::Mat& bgr,
                                            const QuadFit& three, int hidden_side, double aspect,
                                            const cv::Size& image_size, double blur_sigma_px = 0);

}  // namespace camruler::measure
