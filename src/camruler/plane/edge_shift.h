// M-Calib's Algorithms 1 and 2: the translation V_ul that carries the upper edge E_u (where an
// object's top face meets its visible sides) onto the lower edge E_l (where the sides meet the
// plane). For a box, V_ul is the image of the box's height: the top face shifted by V_ul lies
// on the box's footprint, whose plane position is then exact under the plane homography.
//
//   auto initial = camruler::plane::largest_min_distance_shift(upper, lower);   // Algorithm 1
//   auto refined = camruler::plane::refine_shift(upper, lower, *initial, 200);  // Algorithm 2
//   cv::Point2d v = refined->vector();
//
// Pure functions on point sets (pixels); exact nearest-point distances.
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler::plane {

struct EdgeShift {
  size_t start_index = 0;  // into the upper edge
  size_t end_index = 0;    // into the lower edge
  cv::Point2d start, end;
  double cost = 0;  // Algorithm 1: the start's distance to E_l; Algorithm 2: the summed distance
  cv::Point2d vector() const { return end - start; }
};

// Algorithm 1: for every point of E_u its smallest distance to E_l; the vector of the largest of
// these smallest distances (from that E_u point to its nearest E_l point). nullopt if either
// edge is empty.
std::optional<EdgeShift> largest_min_distance_shift(const std::vector<cv::Point2d>& upper,
                                                    const std::vector<cv::Point2d>& lower);

// Algorithm 2: keeps the start of `initial`, tries as ends the k points of E_l nearest to
// initial's end (including it), shifts all of E_u by each candidate vector and keeps the one
// whose shifted E_u has the smallest sum of distances to E_l. k < 1: all points of E_l.
std::optional<EdgeShift> refine_shift(const std::vector<cv::Point2d>& upper,
                                      const std::vector<cv::Point2d>& lower,
                                      const EdgeShift& initial, int k);

// Sum over `points` (each shifted by `shift`) of the distance to the nearest point of `targets`.
double summed_nearest_distance(const std::vector<cv::Point2d>& points, const cv::Point2d& shift,
                               const std::vector<cv::Point2d>& targets);

}  // namespace camruler::plane
