#include "camruler/solid/height_from_edges.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler::solid {
namespace {

// Bilinear look-up in a CV_32F map; `outside` beyond it.
float sample(const cv::Mat& map, const cv::Point2d& p, float outside) {
  const double x = p.x, y = p.y;
  if (!(x >= 0 && y >= 0 && x <= map.cols - 1 && y <= map.rows - 1)) return outside;
  const int x0 = std::min(int(x), map.cols - 2), y0 = std::min(int(y), map.rows - 2);
  if (x0 < 0 || y0 < 0) return map.at<float>(int(y), int(x));
  const double fx = x - x0, fy = y - y0;
  const float* r0 = map.ptr<float>(y0);
  const float* r1 = map.ptr<float>(y0 + 1);
  return float((1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) +
               fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]));
}

}  // namespace

std::optional<EdgeHeight> height_from_edges(const PosedCamera& camera,
                                            const std::vector<cv::Point2d>& upper,
                                            const std::vector<cv::Point2d>& lower,
                                            const EdgeHeightOptions& options) {
  if (upper.size() < 5 || lower.size() < 5) return std::nullopt;
  const PosedCamera& pose = camera;

  // Distance map of E_l over its box, with a margin of cap_px.
  std::vector<cv::Point2f> lower_f(lower.begin(), lower.end());
  const int margin = int(std::ceil(options.cap_px)) + 2;
  const cv::Rect box =
      cv::boundingRect(lower_f) + cv::Size(2 * margin, 2 * margin) - cv::Point(margin, margin);
  cv::Mat raster(box.size(), CV_8U, cv::Scalar(255));
  for (const cv::Point2d& p : lower) {
    const cv::Point q(int(std::lround(p.x)) - box.x, int(std::lround(p.y)) - box.y);
    if (q.inside(cv::Rect(0, 0, box.width, box.height))) raster.at<uint8_t>(q) = 0;
  }
  cv::Mat distance;
  cv::distanceTransform(raster, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);

  // Rays of the (subsampled) E_u points in the plane frame.
  const size_t stride = std::max<size_t>(1, upper.size() / size_t(std::max(1, options.max_points)));
  std::vector<cv::Point2d> pixels;
  for (size_t k = 0; k < upper.size(); k += stride) pixels.push_back(upper[k]);
  std::vector<cv::Point2d> undistorted = pixels;
  if (!pose.distortion.empty())
    cv::undistortPoints(pixels, undistorted, cv::Mat(pose.camera_matrix), pose.distortion,
                        cv::noArray(), cv::Mat(pose.camera_matrix));
  const cv::Matx33d rt = pose.rotation_cam_from_plane.t();
  const cv::Matx33d k_inv = pose.camera_matrix.inv();
  const cv::Vec3d eye = -(rt * pose.translation_cam_from_plane);
  std::vector<cv::Vec3d> rays;
  for (const cv::Point2d& p : undistorted) {
    const cv::Vec3d ray = rt * (k_inv * cv::Vec3d(p.x, p.y, 1));
    if (std::abs(ray[2]) > 1e-12) rays.push_back(ray);
  }
  if (rays.size() < 5) return std::nullopt;

  const float cap = float(options.cap_px);
  std::vector<cv::Point3d> feet(rays.size());
  std::vector<cv::Point2d> feet_px;
  auto cost = [&](double h) {
    const double z = camera.up_sign * h;
    size_t n = 0;
    for (const cv::Vec3d& ray : rays) {
      const double t = std::max(0.0, (z - eye[2]) / ray[2]);
      // The plane point below the rim point, in the camera frame.
      feet[n++] = cv::Point3d(pose.rotation_cam_from_plane *
                                  cv::Vec3d(eye[0] + t * ray[0], eye[1] + t * ray[1], 0) +
                              pose.translation_cam_from_plane);
    }
    if (pose.distortion.empty()) {
      feet_px.resize(feet.size());
      for (size_t k = 0; k < feet.size(); ++k) {
        const cv::Vec3d q = pose.camera_matrix * cv::Vec3d(feet[k].x, feet[k].y, feet[k].z);
        feet_px[k] = {q[0] / q[2], q[1] / q[2]};
      }
    } else {
      cv::projectPoints(feet, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(pose.camera_matrix),
                        pose.distortion, feet_px);
    }
    double sum = 0;
    for (const cv::Point2d& p : feet_px)
      sum += std::min(cap, sample(distance, p - cv::Point2d(box.tl()), cap));
    return sum / double(feet_px.size());
  };

  // Coarse scan, then golden-section search in the bracket around the best step.
  double best_h = 0, best_cost = 1e30;
  for (double h = options.coarse_step_mm; h <= options.max_height_mm + 1e-9;
       h += options.coarse_step_mm) {
    const double c = cost(h);
    if (c < best_cost) best_cost = c, best_h = h;
  }
  if (best_cost >= options.cap_px) return std::nullopt;
  double a = std::max(0.0, best_h - options.coarse_step_mm), b = best_h + options.coarse_step_mm;
  const double g = (std::sqrt(5.0) - 1) / 2;
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double c1 = cost(x1), c2 = cost(x2);
  while (b - a > options.tolerance_mm) {
    if (c1 < c2) {
      b = x2, x2 = x1, c2 = c1, x1 = b - g * (b - a), c1 = cost(x1);
    } else {
      a = x1, x1 = x2, c1 = c2, x2 = a + g * (b - a), c2 = cost(x2);
    }
  }
  EdgeHeight out;
  out.height_mm = 0.5 * (a + b);
  out.mean_distance_px = cost(out.height_mm);
  out.points = int(rays.size());
  if (out.mean_distance_px > best_cost) out.height_mm = best_h, out.mean_distance_px = best_cost;
  return out;
}

}  // namespace camruler::solid
