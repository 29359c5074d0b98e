// Lines in the image plane and their robust fitting, for the sheet's sub-pixel edges.
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler {

struct Line2d {
  cv::Point2d point;      // a point on the line
  cv::Point2d direction;  // unit vector
  // Signed distance of p from the line (positive to the left of `direction` in a y-down image).
  double signed_distance(const cv::Point2d& p) const {
    const cv::Point2d d = p - point;
    return direction.x * d.y - direction.y * d.x;
  }
};

std::optional<cv::Point2d> intersect(const Line2d& a, const Line2d& b);

struct LineFit {
  Line2d line;
  std::vector<char> inlier;  // per input point
  int inlier_count = 0;
  double rms = 0;  // RMS distance of the inliers to the line
};

// RANSAC over point pairs (deterministic), then total least squares on the inliers, twice.
// `inlier_distance`: in the points' units. nullopt with fewer than 2 inliers.
std::optional<LineFit> fit_line_robust(const std::vector<cv::Point2d>& points,
                                       double inlier_distance);

// Total least squares line through all points (at least 2).
std::optional<Line2d> fit_line_tls(const std::vector<cv::Point2d>& points);

}  // namespace camruler
