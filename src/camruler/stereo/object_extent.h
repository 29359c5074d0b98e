// An object's 3D extent from the disparity inside its box, beside the box-times-Z/f size: dense
// disparity over the box and a strip of ground under it (box_disparity.h), the object's own
// pixels told from the background by their depth, triangulated into 3D points, and an upright
// box fitted to them (upright_box_fit.h).
//
// Which pixels are the object's: those whose depth lies in the connected run of depths (a depth
// histogram without a gap) around the match's distance, not in a nearer object's box, and not on
// the ground. The ground is a plane fitted (RANSAC, tilted at most max_ground_tilt_deg from the
// camera's vertical) to the strip under the box; it gives the vertical and the object's bottom.
// Without it the camera's y axis is taken as the vertical.
//
//   ObjectExtent e = measure_object_extent(left_gray, right_gray, box, match.disparity_px,
//                                          model, principal_point, nearer_boxes);
#pragma once

#include "camruler/stereo/box_disparity.h"
#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/ncc_matcher.h"
#include "camruler/stereo/upright_box_fit.h"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace camruler::stereo {

struct ObjectExtentOptions {
  RegionDisparityOptions disparity;
  double strip_below = 0.3;  // ground strip under the box, a fraction of the box's height
  // The region matched reaches this fraction of the box beside and above it (SGBM needs the
  // context at the object's edges); the strip too reaches beside it.
  double margin_beside = 0.1;
  int min_points = 30;  // fewer of the object's pixels with a disparity: no box
  double max_ground_tilt_deg = 40;
};

struct ObjectExtent {
  std::optional<FittedBox3d> box;  // nullopt: reason says why
  std::string reason;
  // Median depth of the object's points (its visible surface), mm; nullopt without points.
  std::optional<double> surface_distance_mm;
  bool ground_found = false;
  int points = 0;  // the object's pixels with a disparity (at the reduced scale)
  // The box's 8 corners in the left image (bottom face then top face, each in order round it),
  // for drawing; empty without a box.
  std::vector<cv::Point2d> corners_px;
};

// box: left image pixels (pixel i covers [i, i + 1)); disparity_px: the object's match (its
// visible surface); model: pixel disparities to depth and mm per pixel; principal_px: the
// rectified left camera's principal point (OpenCV's pixel-centre convention). nearer: boxes of
// objects in front of this one (their pixels are not this object's).
ObjectExtent measure_object_extent(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                   const cv::Rect2d& box, double disparity_px,
                                   const DistanceModel& model, const cv::Point2d& principal_px,
                                   const std::vector<cv::Rect2d>& nearer,
                                   const ObjectExtentOptions& options = {});

// Every matched box of a frame (boxes[i] with matches[i]); the boxes in front of each, by
// order_boxes_by_depth (box_occlusion.h), are left out of its pixels. Unmatched: nullopt.
std::vector<std::optional<ObjectExtent>> measure_object_extents(
    const cv::Mat& left_gray, const cv::Mat& right_gray, const std::vector<cv::Rect2d>& boxes,
    const std::vector<StereoMatch>& matches, const DistanceModel& model,
    const cv::Point2d& principal_px, const ObjectExtentOptions& options = {});

}  // namespace camruler::stereo
