#include "camruler/core/look_at.h"

#include <cmath>

namespace camruler {

Rigid3d look_at(const cv::Point3d& eye_in_world, const cv::Point3d& target_in_world,
                const cv::Vec3d& up_in_world, const cv::Vec3d& fallback_up_in_world,
                double roll_rad) {
  const cv::Vec3d eye(eye_in_world.x, eye_in_world.y, eye_in_world.z);
  cv::Vec3d z = cv::Vec3d(target_in_world.x, target_in_world.y, target_in_world.z) - eye;
  z = cv::normalize(z);
  // The camera's y points down in the image: opposite to "up" projected onto the image plane.
  auto down_across_axis = [&z](const cv::Vec3d& up) { return -(up - z * z.dot(up)); };
  cv::Vec3d y = down_across_axis(cv::normalize(up_in_world));
  if (cv::norm(y) < 1e-6) y = down_across_axis(cv::normalize(fallback_up_in_world));
  y = cv::normalize(y);
  const cv::Vec3d x = y.cross(z);
  const double c = std::cos(roll_rad), s = std::sin(roll_rad);
  const cv::Vec3d xr = c * x + s * y;
  const cv::Vec3d yr = -s * x + c * y;
  Rigid3d cam_from_world;
  cam_from_world.rotation = cv::Matx33d(xr[0], xr[1], xr[2], yr[0], yr[1], yr[2], z[0], z[1], z[2]);
  cam_from_world.translation = -(cam_from_world.rotation * eye);
  return cam_from_world;
}

}  // namespace camruler
