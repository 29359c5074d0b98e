// Shape of a region given as a CV_8U mask (255 inside): how compact it is, and its largest piece.
#pragma once

#include <opencv2/core.hpp>

namespace camruler::measure {

// Area over the area of its convex hull, 0..1 (0 for fewer than three pixels).
double mask_solidity(const cv::Mat& mask);

// The largest 8-connected piece of `mask` (all zero when it is empty).
cv::Mat largest_piece(const cv::Mat& mask);

}  // namespace camruler::measure
