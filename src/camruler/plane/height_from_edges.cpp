#include "camruler/plane/height_from_edges.h"

#include "camruler/plane/cuboid_fit.h"

namespace camruler::plane {

std::optional<EdgeHeight> height_from_edges(const PlaneCalibration& cal,
                                            const std::vector<cv::Point2d>& upper,
                                            const std::vector<cv::Point2d>& lower,
                                            const EdgeHeightOptions& options) {
  if (!cal.pose) return std::nullopt;
  return solid::height_from_edges(posed_camera_of(cal), upper, lower, options);
}

}  // namespace camruler::plane
