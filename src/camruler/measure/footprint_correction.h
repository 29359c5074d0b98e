// Footprint of an object of known height from its silhouette (for `--object-height`).
//
// A vertical prism of height h (box, cylinder, stapler) seen from above a plane: the silhouette
// mapped to the plane (z = 0) contains the footprint, because the whole object projects onto the
// plane beyond its base; mapped to the plane z = h it contains the top face, which for a prism is
// the footprint. Their intersection is the footprint, exact on the side facing the camera
// (where the base edge bounds the silhouette) and on the far side (where the top edge does).
#pragma once

#include "camruler/core/camera_from_homography.h"
#include "camruler/core/plane_homography.h"

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::measure {

// `contour_in_image`: silhouette (px). Returns the corrected outline in sheet mm.
std::vector<cv::Point2d> correct_footprint(const std::vector<cv::Point2d>& contour_in_image,
                                           const PlaneHomography& sheet_from_image,
                                           const Rigid3d& cam_from_sheet,
                                           const cv::Matx33d& intrinsics, double height_mm);

}  // namespace camruler::measure
