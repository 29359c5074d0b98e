// Disc reference (a coin of known diameter, the classic OpenCV "measuring size" tutorial): scale
// only, no perspective correction, so it is exact only for a camera held square to the table.
//
// Model-free: foreground blobs are segmented against the table by their colour distance from the
// image border's dominant colour (Otsu), each blob is refined at full resolution by a threshold
// halfway between its own colour and the table around it (so blur does not bias its size) with a
// sub-pixel outline. The candidates for the reference are the blobs that pass a circle gate
// (fitted-ellipse residual, area over ellipse area, axis ratio); which of them is the reference is
// choose_reference_disc()'s decision (below). Scale = diameter_mm / major axis px of the rim
// (disc_rim_circle.h: the outline's shadow side left out), since the major axis of a slightly
// tilted disc is its unforeshortened diameter. Other round blobs (coins, washers) are reported
// as discs ("disc" label) of their rim's diameter.
//
//   MeasureOptions options;
//   options.reference = *parse_reference_spec("disc:24.26");
//   MeasureReport report = measure_with_disc(bgr, options);  // measure_image() calls it too
#pragma once

#include "camruler/measure/measure_pipeline.h"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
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

// Discs of which the larger is at most this much wider are "similar": either could be the coin
// (coins of one currency span about this range), so a guess between them is not made.
inline constexpr double kSimilarDiscRatio = 1.5;

struct DiscCandidate {
  cv::Point2d center_px;
  double diameter_px = 0;
};

struct DiscChoice {
  std::optional<size_t> index;  // into the candidates; nullopt: failure and message say why
  MeasureFailure failure = MeasureFailure::kNone;
  std::string message;
  std::string note;  // how the disc was chosen, when there was a choice
};

// The reference among the discs found, by spec.disc_position:
// - kAny: the only disc; among several, the leftmost when no two are similar in size (with a
//   note), else kAmbiguousReference and a message that names the position of each disc
//   (left, top-right, largest, ..., or X,Y);
// - a direction or size: the disc furthest that way, unless the next one is about as far (within
//   half a diameter, or 3 % in size): then kAmbiguousReference, naming other positions;
// - kAtPixel: the disc under the position (within 1.25 radii of its centre), else kNoReference.
// Positions in messages are candidate pixels times photo_px_per_px (the photo's own pixels when
// the image was decoded smaller).
DiscChoice choose_reference_disc(const std::vector<DiscCandidate>& discs, const ReferenceSpec& spec,
                                 cv::Size image_size, double photo_px_per_px = 1.0);

// Requires options.reference.is_disc(). report.sheet holds the disc (is_disc, centre, radius,
// bounding-box corners, a scaling sheet_from_image); objects are in mm in the image's own axes
// (image px * scale).
MeasureReport measure_with_disc(const cv::Mat& bgr, const MeasureOptions& options);

}  // namespace camruler::measure
