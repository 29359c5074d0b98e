// Camera focal length and pose from the homography of a known plane (Zhang's constraints with
// the principal point at the image centre and square pixels).
//
// `image_from_plane` maps metric plane coordinates (mm) to pixels: x_img ~ K [r1 r2 t] (X, Y, 1).
#pragma once

#include "camruler/core/rigid3d.h"

#include <opencv2/core.hpp>

#include <optional>

namespace camruler {

// Focal length (px) from the orthogonality of the plane's axes. nullopt when the plane is seen
// too close to straight-on for it to be defined (both vanishing points near infinity).
// Needs only the plane's axes to be orthogonal, not their scale, so it works before the sheet's
// orientation is known.
std::optional<double> focal_from_homography(const cv::Matx33d& image_from_plane,
                                            const cv::Point2d& principal_point);

// Ratio |r2| / |r1| of the plane axes' scales implied by the homography for a given focal
// length: the true aspect of a rectangle mapped from the unit square.
double axis_scale_ratio(const cv::Matx33d& image_from_plane, const cv::Matx33d& intrinsics);

// cam_from_plane: the rotation's columns are r1 r2 r3 (r3 = r1 x r2), the translation is the plane
// origin in the camera frame (mm), in front of the camera. nullopt if degenerate.
std::optional<Rigid3d> pose_from_homography(const cv::Matx33d& image_from_plane,
                                            const cv::Matx33d& intrinsics);

// Homography from the plane parallel to the sheet at `height_mm` towards the camera, in the
// sheet's metric coordinates, to the image.
cv::Matx33d image_from_raised_plane(const Rigid3d& cam_from_plane, const cv::Matx33d& intrinsics,
                                    double height_mm);

}  // namespace camruler
