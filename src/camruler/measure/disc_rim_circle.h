// The circle of a coin's rim from its outline, where part of the outline is pushed outward: a
// coin's soft shadow and its visible edge wall join its outline on one side and stretch it into
// an egg, so a least-squares ellipse or the major axis over-states the diameter by several per
// cent. The rim circle is the one that most of the outline follows closely: hypotheses from three
// points spread around the outline, the one with the most points within a pixel or two wins, then
// a least-squares circle through those points. A slightly tilted disc's ellipse stays within the
// inlier band, so an ellipse through the inliers keeps its unforeshortened major axis.
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler::measure {

struct RimCircle {
  cv::Point2d center;
  double radius = 0;
  double inlier_fraction = 0;        // share of the outline within the inlier band of the circle
  double rms_px = 0;                 // radial RMS of those points
  std::vector<cv::Point2d> inliers;  // the outline points that follow the rim
};

// nullopt for fewer than 12 points or no circle that a third of the outline follows.
std::optional<RimCircle> fit_rim_circle(const std::vector<cv::Point2d>& outline_px);

}  // namespace camruler::measure
