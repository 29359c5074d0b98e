// Sheet hypotheses from straight edges: long line segments (Canny + probabilistic Hough on a
// downscaled copy) merged into lines, each knowing its brighter side; two pairs of roughly
// opposite lines whose bright sides face each other make a quadrilateral, scored by the fraction
// of each side between its corners that is an edge with the paper's polarity. Needs no region to
// be brighter than the table and no corner to be visible (corners are intersections), so it
// covers light tables and objects lying across the sheet's sides and corners.
#pragma once

#include "camruler/measure/sheet_quad.h"

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::measure {

// `small_bgr`: the downscaled photo; `to_full`: factor from its pixels to the full image's;
// `aspect` (>= 1): the reference's long side over its short one; quadrilaterals that no plausible
// camera sees as that rectangle (sheet_orientation.h) are dropped, and the prior of the others
// falls with their shape error (0: every shape is kept, ordered by its sides alone). `downscale`:
// the lines are searched on `small_bgr` reduced by this factor (1: as it is; 0.5: where a faint
// edge on a finely textured table stands out). At most `max_candidates`, best first.
std::vector<QuadCandidate> line_candidates(const cv::Mat& small_bgr, double to_full, double aspect,
                                           double downscale = 1.0, int max_candidates = 10);

}  // namespace camruler::measure
