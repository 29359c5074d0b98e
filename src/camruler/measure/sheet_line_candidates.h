// Sheet hypotheses from straight edges: long line segments (Canny + probabilistic Hough on a
// downscaled copy) merged into lines, each knowing its brighter side; two pairs of roughly
// opposite lines whose bright sides face each other make a quadrilateral, scored by the fraction
// of each side between its corners that is an edge with the paper's polarity. Needs no region to
// be brighter than the table and no corner to be visible (corners are intersections), so it
// covers light tables and objects lying across the sheet's sides and corners. Lines are searched
// at the given scale and at half of it, where a faint edge on a finely textured table stands out.
#pragma once

#include "camruler/measure/sheet_quad.h"

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::measure {

// `small_bgr`: the downscaled photo; `to_full`: factor from its pixels to the full image's;
// `aspect` (>= 1): the reference's long side over its short one. Quadrilaterals that no plausible
// camera sees as that rectangle (sheet_orientation.h) are dropped, and the prior of the others
// falls with their shape error. At most `max_candidates` from each of the two scales, best first.
std::vector<QuadCandidate> line_candidates(const cv::Mat& small_bgr, double to_full, double aspect,
                                           int max_candidates = 10);

}  // namespace camruler::measure
