// Drawing of a work-plane localization (camruler locate --annotate, the web app): silhouettes,
// top faces S_u, the edges E_u (yellow) and E_l (magenta), V_ul (arrow), the naive (red),
// corrected (green) and cuboid (blue, with its wireframe) centres, and the plane's axes.
#pragma once

#include "camruler/plane/board_calibration.h"
#include "camruler/plane/locate.h"

#include <opencv2/core.hpp>

namespace camruler::io {

cv::Mat annotate_locate(const cv::Mat& bgr, const plane::PlaneCalibration& calibration,
                        const plane::LocateReport& report);

}  // namespace camruler::io
