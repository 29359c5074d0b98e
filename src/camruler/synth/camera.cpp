// Pinhole camera, look-at placement and the sheet frame of scene.h.
#include "camruler/synth/scene.h"

#include "camruler/core/look_at.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace camruler::synth {

std::optional<cv::Point2d> PinholeCamera::project(const cv::Point3d& point_in_world) const {
  const cv::Vec3d p =
      cam_from_world.rotation * cv::Vec3d(point_in_world.x, point_in_world.y, point_in_world.z) +
      cam_from_world.translation;
  if (p[2] <= 1e-9) return std::nullopt;
  const double x = p[0] / p[2], y = p[1] / p[2];
  const double k1 = distortion[0], k2 = distortion[1], p1 = distortion[2], p2 = distortion[3],
               k3 = distortion[4];
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  return cv::Point2d(fx * xd + cx, fy * yd + cy);
}

cv::Point3d PinholeCamera::center_in_world() const {
  const cv::Vec3d c = -(cam_from_world.rotation.t() * cam_from_world.translation);
  return {c[0], c[1], c[2]};
}

PinholeCamera look_at(const cv::Point3d& eye_in_world, const cv::Point3d& target_in_world,
                      double roll_rad, double f_px, int width, int height) {
  PinholeCamera cam;
  cam.width = width;
  cam.height = height;
  cam.fx = cam.fy = f_px;
  cam.cx = width / 2.0;
  cam.cy = height / 2.0;
  // Without roll, world +y points up in the image, so a straight-down camera sees world x to
  // the right; when looking along world y, world +z takes that role.
  cam.cam_from_world =
      camruler::look_at(eye_in_world, target_in_world, {0, 1, 0}, {0, 0, 1}, roll_rad);
  return cam;
}

double camera_tilt_deg(const PinholeCamera& camera) {
  // The optical axis in the world is the third row of cam_from_world.
  const cv::Matx33d& r = camera.cam_from_world.rotation;
  const double down = -r(2, 2);
  return std::acos(std::clamp(down, -1.0, 1.0)) * 180.0 / CV_PI;
}

const char* lighting_name(Lighting lighting) {
  switch (lighting) {
    case Lighting::kControlled:
      return "controlled";
    case Lighting::kDaylight:
      return "daylight";
    case Lighting::kDim:
      return "dim";
    case Lighting::kFlash:
      return "flash";
    case Lighting::kMixed:
      return "mixed";
  }
  return "controlled";
}

std::optional<Lighting> parse_lighting(const std::string& name) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char ch) { return char(std::tolower(ch)); });
  for (Lighting l : kAllLightings)
    if (lower == lighting_name(l)) return l;
  return std::nullopt;
}

cv::Point2d SheetPlacement::world_from_sheet(const cv::Point2d& point_in_sheet) const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return {corner_in_world.x + c * point_in_sheet.x - s * point_in_sheet.y,
          corner_in_world.y + s * point_in_sheet.x + c * point_in_sheet.y};
}

cv::Point2d SheetPlacement::sheet_from_world(const cv::Point2d& point_in_world) const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const cv::Point2d d = point_in_world - corner_in_world;
  return {c * d.x + s * d.y, -s * d.x + c * d.y};
}

}  // namespace camruler::synth
