// Sheet hypotheses from regions of a downscaled copy of the photo: the outline of a region that
// may be the paper, reduced to the four sides of its convex hull.
//
// Two kinds of region, because the paper is not always the brightest thing in the photo:
// - bright, low-saturation regions at several thresholds (a dark or mid-tone table);
// - regions bounded by edges: connected areas free of Canny edges at several thresholds. Paper is
//   smooth, a textured table breaks up into small pieces, and on a smooth light table the paper's
//   own edge separates the two however little darker the table is.
#pragma once

#include "camruler/measure/sheet_quad.h"

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::measure {

// `small_bgr`: the downscaled photo; `to_full`: factor from its pixels to the full image's.
std::vector<QuadCandidate> bright_region_candidates(const cv::Mat& small_bgr, double to_full);
std::vector<QuadCandidate> edge_region_candidates(const cv::Mat& small_bgr, double to_full);

}  // namespace camruler::measure
