// Whether a quadrilateral in the image can be a rectangle of a known aspect ratio seen by a
// pinhole camera (square pixels, principal point at the image centre) with a plausible focal
// length, and which of its side pairs is then the long one.
//
// For each focal length f the homography from the unit square to the quadrilateral gives the two
// plane axes r1 = K^-1 h1 and r2 = K^-1 h2: a true rectangle has r1 orthogonal to r2 and
// |r2| / |r1| equal to its aspect (or its inverse). The error at f combines the angle between the
// axes' deviation from 90 degrees (radians) and |log(ratio / aspect)|; the fit is the f of least
// error over the plausible range. A quadrilateral no plausible camera can see as that rectangle
// has a large error at every f.
//
//   auto fit = fit_rectangle_in_perspective(image_from_unit, {w / 2.0, h / 2.0}, 297.0 / 210.0,
//                                          0.35 * max_side, 3.5 * max_side);
//   if (fit && fit->error < 0.1) ...
#pragma once

#include <opencv2/core.hpp>

#include <optional>

namespace camruler {

struct RectangleInPerspective {
  double focal_px = 0;  // the plausible focal length that explains the shape best
  double axis_ratio =
      0;  // |r2| / |r1| at that focal length (> 1: the unit square's y side is long)
  double aspect_error = 0;  // |log(max(ratio, 1/ratio) / aspect)|
  double angle_error = 0;   // |angle(r1, r2) - 90 deg|, radians
  double error = 0;         // hypot(aspect_error, angle_error)
};

// `image_from_unit_square` maps (0,0) (1,0) (1,1) (0,1) to the quadrilateral's corners.
// `aspect` >= 1. The focal range is searched on a logarithmic grid and refined around its best
// point. nullopt when the homography is degenerate.
std::optional<RectangleInPerspective> fit_rectangle_in_perspective(
    const cv::Matx33d& image_from_unit_square, const cv::Point2d& principal_point, double aspect,
    double min_focal_px, double max_focal_px);

}  // namespace camruler
