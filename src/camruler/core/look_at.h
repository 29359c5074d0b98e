// The pose of a camera placed at `eye` and looking at `target`: the one look-at of camruler (the
// synthetic sheet, stereo and work-plane scenes all place their cameras with it).
//
//   camruler::Rigid3d cam_from_world =
//       camruler::look_at({0, -300, 400}, {0, 0, 0}, {0, 0, 1}, 0.0);   // the horizon level
//
// Convention: `up_in_world` points up in the image (the camera's -y is its part perpendicular to
// the optical axis), then the camera is rolled by roll_rad about its optical axis (image x towards
// image y). Where the optical axis is parallel to `up_in_world` (within a micro-radian), that "up"
// is not defined and `fallback_up_in_world` takes its place.
#pragma once

#include "camruler/core/rigid3d.h"

#include <opencv2/core.hpp>

namespace camruler {

Rigid3d look_at(const cv::Point3d& eye_in_world, const cv::Point3d& target_in_world,
                const cv::Vec3d& up_in_world, const cv::Vec3d& fallback_up_in_world,
                double roll_rad);

}  // namespace camruler
