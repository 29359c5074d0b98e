// Dimensions of a planar shape, computed from its outline in plane millimetres. The same function
// gives the measurement (from a segmented contour) and the ground truth (from a generated
// object's exact outline), so both follow one definition.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace camruler {

struct ShapeMetrics {
  double length_mm = 0;    // long side of the minimum-area rectangle
  double width_mm = 0;     // short side of the minimum-area rectangle
  double angle_deg = 0;    // direction of the long side from the plane's x axis, in [0, 180)
  double extent_x_mm = 0;  // width along the plane's x axis (axis-aligned box)
  double extent_y_mm = 0;  // height along the plane's y axis
  double diagonal_mm = 0;  // sqrt(extent_x^2 + extent_y^2): Eq. 1 of the A4 paper
  double area_mm2 = 0;
  double max_feret_mm = 0;  // largest distance between two outline points
  cv::Point2d centroid_mm;  // area centroid
};

// `outline_mm`: a closed polygon (first point not repeated), at least 3 points.
ShapeMetrics compute_shape_metrics(const std::vector<cv::Point2d>& outline_mm);

// Area of a closed polygon (shoelace, double precision), whatever its orientation.
double polygon_area(const std::vector<cv::Point2d>& polygon);

// Eq. 1 of the A4 paper: the diagonal of a w x h box.
inline double box_diagonal(double w, double h) {
  return std::sqrt(w * w + h * h);
}

}  // namespace camruler
