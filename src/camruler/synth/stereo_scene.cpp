#include "camruler/synth/stereo_scene.h"

#include <cmath>

namespace camruler::synth {

// Rodrigues' formula (the synth layer does not link calib3d for cv::Rodrigues).
cv::Matx33d StereoRigSpec::rotation_right_from_left() const {
  const double theta = cv::norm(right_rotation_rad);
  if (theta < 1e-15) return cv::Matx33d::eye();
  const cv::Vec3d k = right_rotation_rad / theta;
  const cv::Matx33d K(0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0);
  return cv::Matx33d::eye() + std::sin(theta) * K + (1 - std::cos(theta)) * (K * K);
}

cv::Vec3d StereoRigSpec::translation_right_from_left() const {
  return -(rotation_right_from_left() * cv::Vec3d(baseline_mm, 0, 0));
}

PinholeCamera StereoRigSpec::right() const {
  PinholeCamera cam = left;
  const cv::Matx33d r = rotation_right_from_left();
  cam.cam_from_world.rotation = r * left.cam_from_world.rotation;
  cam.cam_from_world.translation =
      r * left.cam_from_world.translation + translation_right_from_left();
  cam.fx = left.fx * right_focal_scale;
  cam.fy = left.fy * right_focal_scale;
  if (right_distortion) cam.distortion = *right_distortion;
  return cam;
}

StereoRigSpec downward_rig(double height_mm, const cv::Point2d& below_in_world, double f_px,
                           int width, int height, double baseline_mm) {
  StereoRigSpec rig;
  PinholeCamera& cam = rig.left;
  cam.width = width;
  cam.height = height;
  cam.fx = cam.fy = f_px;
  cam.cx = width / 2.0;
  cam.cy = height / 2.0;
  // Camera x = world x, camera y = world -y, camera z (forward) = world -z.
  cam.cam_from_world.rotation = cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1);
  const cv::Vec3d eye(below_in_world.x - baseline_mm / 2, below_in_world.y, height_mm);
  cam.cam_from_world.translation = -(cam.cam_from_world.rotation * eye);
  rig.baseline_mm = baseline_mm;
  return rig;
}

RenderedStereo render_stereo(const SceneSpec& spec, const StereoRigSpec& rig) {
  RenderedStereo out;
  SceneSpec s = spec;
  s.camera = rig.left;
  RenderedScene left = render_scene(s);
  s.camera = rig.right();
  s.noise_seed = spec.noise_seed + 1;
  RenderedScene right = render_scene(s);
  out.left = left.bgr;
  out.right = right.bgr;
  out.left_truth = left.truth;
  return out;
}

}  // namespace camruler::synth
