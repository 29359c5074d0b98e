// Height of a box from its two edges E_u and E_l, with the camera pose of a work-plane
// calibration: the height-aware counterpart of M-Calib's Algorithm 2. The search itself is the
// solid layer's (solid/height_from_edges.h, shared with `camruler measure`).
//
//   auto h = camruler::plane::height_from_edges(calibration, upper, lower, {});
//   if (h) use(h->height_mm);
#pragma once

#include "camruler/plane/board_calibration.h"
#include "camruler/solid/height_from_edges.h"

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler::plane {

using EdgeHeightOptions = solid::EdgeHeightOptions;
using EdgeHeight = solid::EdgeHeight;

// nullopt without a camera pose, with fewer than 5 points on either edge, or when no height
// in (0, max_height_mm] brings the feet within cap_px of E_l on average.
std::optional<EdgeHeight> height_from_edges(const PlaneCalibration& calibration,
                                            const std::vector<cv::Point2d>& upper_edge,
                                            const std::vector<cv::Point2d>& lower_edge,
                                            const EdgeHeightOptions& options);

}  // namespace camruler::plane
