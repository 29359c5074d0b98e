// A slanted surface in a rectified pair: a plane's disparity is affine in the image, and a
// vertical one's (the sides and backs of vehicles, seen by a rig with a level axis) depends on
// the column alone, d = a u + c. ncc_matcher.h fits it to an object's patch disparities and
// reports its median over the pixels the object covers.
//
//   auto line = fit_disparity_line(patch_centres, patch_disparities, &tolerance);
//   double d = median_over_slanted_object(samples_of_the_line_over_the_box);
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler::stereo {

// d = a u + c through the points with the most inliers (|d - fit| <= tolerance(fit)), then
// refined by least squares on them; every pair is tried, so the result is reproducible.
struct DisparityLine {
  double a = 0, c = 0;
  int inliers = 0;
  std::vector<bool> inlier;
};

// at: the points' image positions (only x is used); tolerance(fit): how far a disparity may lie
// from the line's value and still count. nullopt with fewer than 6 points or inliers.
std::optional<DisparityLine> fit_disparity_line(const std::vector<cv::Point2d>& at,
                                                const std::vector<double>& d,
                                                double (*tolerance)(double));

// The median disparity over the pixels a slanted object covers, from the fitted disparity at
// sample points spread evenly over its box. An object of constant height (a vehicle's side)
// looks taller where it is nearer: its image height at a column is proportional to the
// disparity there, and its nearest column spans the whole box. So each sample counts with
// weight d / d_max; an even median would take the box's far end, where the object covers only
// a strip of the box, as fully covered, and lean far.
double median_over_slanted_object(std::vector<double> fitted);

}  // namespace camruler::stereo
