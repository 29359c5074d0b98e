// What lies between two nested sheet outlines that share some sides: when the outer one's extra
// margin looks like the table just beyond it (same brightness and texture) and unlike the paper
// just inside the inner one, the outer outline runs over table texture (a speckled stone's
// straight run of specks taken for a side) and is not the sheet; the inner one is. Only a
// textured table is told this way: a plain one looks like paper in shade.
//
//   if (margin_is_table(small_luma, 0.25, inner.corners, outer.corners)) drop(outer);
#pragma once

#include "camruler/measure/sheet_quad.h"

#include <opencv2/core.hpp>

namespace camruler::measure {

// `small_luma`: CV_8UC1 copy of the photo at `scale` (its pixels per full-image pixel). `inner`
// lies inside `outer` (full-image px). False unless they share at least two corners (within 2 %
// of the diagonal).
bool margin_is_table(const cv::Mat& small_luma, double scale, const ImageQuad& inner,
                     const ImageQuad& outer);

}  // namespace camruler::measure
