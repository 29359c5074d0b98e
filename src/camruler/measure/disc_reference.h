// Disc reference (a coin of known diameter, the classic OpenCV "measuring size" tutorial): scale
// only, no perspective correction, so it is exact only for a camera held square to the table.
//
// Model-free: foreground blobs are segmented against the table by their colour distance from the
// image border's dominant colour (Otsu), each blob is refined at full resolution by a threshold
// halfway between its own colour and the table around it (so blur does not bias its size) with a
// sub-pixel outline. The reference is the most circular blob (fitted-ellipse residual, area over
// ellipse area, axis ratio); when several blobs pass the circle gate they tie and the leftmost
// wins (the tutorial's convention), with a note. Scale = diameter_mm / major axis px, since the
// major axis of a slightly tilted disc is its unforeshortened diameter.
//
//   MeasureOptions options;
//   options.reference = *parse_reference_spec("disc:24.26");
//   MeasureReport report = measure_with_disc(bgr, options);  // measure_image() calls it too
#pragma once

#include "camruler/measure/measure_pipeline.h"

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::measure {

// A foreground blob and how round it is.
struct RoundnessScore {
  double ellipse_residual = 1;  // RMS of (elliptic radius - 1) of the outline points
  double fill_ratio = 0;        // outline area / fitted ellipse area
  double axis_ratio = 0;        // minor / major axis of the fitted ellipse
  bool passes_circle_gate = false;
  double circularity = 0;  // 0..1, 1 for a perfect disc seen square on
};

RoundnessScore score_roundness(const std::vector<cv::Point2d>& outline_px);

// Requires options.reference.is_disc(). report.sheet holds the disc (is_disc, centre, radius,
// bounding-box corners, a scaling sheet_from_image); objects are in mm in the image's own axes
// (image px * scale).
MeasureReport measure_with_disc(const cv::Mat& bgr, const MeasureOptions& options);

}  // namespace camruler::measure
