#include "camruler/plane/cuboid_fit.h"

namespace camruler::plane {

solid::PosedCamera posed_camera_of(const PlaneCalibration& cal) {
  const CameraPose& p = *cal.pose;
  return {p.intrinsics.camera_matrix, p.cam_from_plane.rotation, p.cam_from_plane.translation,
          p.intrinsics.distortion, cal.up_sign};
}

std::vector<cv::Point2f> project_cuboid_hull(const PlaneCalibration& cal, const Cuboid& cuboid) {
  if (!cal.pose) return {};
  return solid::project_cuboid_hull(posed_camera_of(cal), cuboid);
}

CuboidFitReport fit_cuboid(const PlaneCalibration& cal, const std::vector<cv::Point>& silhouette_px,
                           const std::vector<cv::Point2d>& upper_edge,
                           const std::vector<Cuboid>& starts, const CuboidFitOptions& options) {
  if (!cal.pose) {
    CuboidFitReport report;
    report.reason = "the camera pose is unknown";
    return report;
  }
  const std::vector<cv::Point2f> silhouette(silhouette_px.begin(), silhouette_px.end());
  return solid::fit_cuboid(posed_camera_of(cal), silhouette, upper_edge, starts, options);
}

}  // namespace camruler::plane
