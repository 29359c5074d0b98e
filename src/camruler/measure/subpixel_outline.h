// The outline of a mask's largest blob at sub-pixel precision, shared by the object segmenter
// and the disc (coin) reference: each boundary pixel moves along its outward normal to where an
// interpolated level image crosses a threshold, so the outline does not snap to the pixel grid;
// then a short moving average (5 points, on outlines of 20 points or more) removes the crossings'
// scatter, which would otherwise bias a bounding rectangle outwards.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::measure {

// `mask`: CV_8UC1 blobs; `level`: CV_32FC1 of the same size, high inside. Empty when there is no
// blob, the blob's contour has fewer than `min_points` points, or `level` is under 2 x 2.
std::vector<cv::Point2d> subpixel_outline(const cv::Mat& mask, const cv::Mat& level,
                                          double threshold, int min_points);

}  // namespace camruler::measure
