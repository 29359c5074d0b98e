// The camera of a photo from the homography of a plane in metric coordinates (a sheet of known
// size): its focal length from both constraints the plane's axes give (orthogonal, and of equal
// scale), with the principal point at the image centre and square pixels. The orthogonality
// alone (core/camera_from_homography.h) is undefined whenever the camera tilts about an axis
// parallel to one of the plane's axes; the equal scale is not.
//
//   auto f = focal_from_metric_homography(image_from_sheet_mm, {w / 2.0, h / 2.0});
#pragma once

#include <opencv2/core.hpp>

#include <optional>

namespace camruler::solid {

struct MetricFocal {
  double focal_px = 0;
  double tilt_deg = 0;  // camera axis from the plane's normal at that focal length
};

// nullopt when the view is too close to straight on for a focal length to be defined (tilt
// below `min_tilt_deg`), or when the constraints give none.
std::optional<MetricFocal> focal_from_metric_homography(const cv::Matx33d& image_from_plane_mm,
                                                        const cv::Point2d& principal_point,
                                                        double min_tilt_deg = 8.0);

}  // namespace camruler::solid
