// Pinhole camera, look-at placement and the sheet frame of scene.h.
#include "camruler/synth/scene.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace camruler::synth {

std::optional<cv::Point2d> PinholeCamera::project(const cv::Point3d& point_in_world) const {
  const cv::Vec3d p =
      rotation_cam_from_world * cv::Vec3d(point_in_world.x, point_in_world.y, point_in_world.z) +
      translation_cam_from_world;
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
  const cv::Vec3d c = -(rotation_cam_from_world.t() * translation_cam_from_world);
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
  const cv::Vec3d eye(eye_in_world.x, eye_in_world.y, eye_in_world.z);
  cv::Vec3d z = cv::Vec3d(target_in_world.x, target_in_world.y, target_in_world.z) - eye;
  z = cv::normalize(z);
  // Without roll, world +y points up in the image (camera y, pointing down in the image, is the
  // opposite of world +y projected onto the image plane), so a straight-down camera sees world x
  // to the right. When looking along world y, world +z takes that role.
  cv::Vec3d up(0, 1, 0);
  if (std::abs(z.dot(up)) > 0.999) up = cv::Vec3d(0, 0, 1);
  cv::Vec3d y = -(up - z * z.dot(up));
  y = cv::normalize(y);
  cv::Vec3d x = y.cross(z);
  // Roll about the optical axis.
  const double c = std::cos(roll_rad), s = std::sin(roll_rad);
  const cv::Vec3d xr = c * x + s * y;
  const cv::Vec3d yr = -s * x + c * y;
  cam.rotation_cam_from_world =
      cv::Matx33d(xr[0], xr[1], xr[2], yr[0], yr[1], yr[2], z[0], z[1], z[2]);
  cam.translation_cam_from_world = -(cam.rotation_cam_from_world * eye);
  return cam;
}

double camera_tilt_deg(const PinholeCamera& camera) {
  // The optical axis in the world is the third row of cam_from_world.
  const cv::Matx33d& r = camera.rotation_cam_from_world;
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
