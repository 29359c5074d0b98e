// Drawing of a work-plane localization (camruler locate --annotate, the web app): silhouettes,
// top faces S_u, the edges E_u (yellow) and E_l (magenta), V_ul (arrow), the naive (red),
// corrected (green) and cuboid (blue, with its wireframe) centres, and the plane's axes.
#pragma once

#include "camruler/plane/board_calibration.h"
#include "camruler/plane/locate.h"

#include <opencv2/core.hpp>

#include <string>

namespace camruler::io {

cv::Mat annotate_locate(const cv::Mat& bgr, const plane::PlaneCalibration& calibration,
                        const plane::LocateReport& report);

// For looking at an evaluation's scene: writes DIR/scene_NAME.png, DIR/empty_NAME.png,
// DIR/annotated_NAME.png and per object DIR/object_NAME_ID.png (its annotated box and 20 px
// around). False when a file cannot be written.
bool write_locate_dump(const std::string& dir, const std::string& name, const cv::Mat& scene_bgr,
                       const cv::Mat& empty_bgr, const plane::PlaneCalibration& calibration,
                       const plane::LocateReport& report);

}  // namespace camruler::io
