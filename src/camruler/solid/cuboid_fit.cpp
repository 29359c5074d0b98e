#include "camruler/solid/cuboid_fit.h"

#include "camruler/solid/convex_silhouette.h"
#include "camruler/solid/least_squares.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler::solid {

std::array<cv::Point3d, 8> cuboid_corners(const Cuboid& b) {
  const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
  const double hx[4] = {-1, 1, 1, -1}, hy[4] = {-1, -1, 1, 1};
  std::array<cv::Point3d, 8> out;
  for (int k = 0; k < 4; ++k) {
    const double lx = hx[k] * b.length_mm / 2, ly = hy[k] * b.width_mm / 2;
    const cv::Point2d p = b.center_in_plane + cv::Point2d(c * lx - s * ly, s * lx + c * ly);
    out[size_t(k)] = {p.x, p.y, 0};
    out[size_t(k) + 4] = {p.x, p.y, b.height_mm};
  }
  return out;
}

namespace {

Cuboid from_params(const std::vector<double>& x) {
  Cuboid b;
  b.center_in_plane = {x[0], x[1]};
  b.yaw_rad = x[2];
  b.length_mm = std::abs(x[3]);
  b.width_mm = std::abs(x[4]);
  b.height_mm = std::abs(x[5]);
  return b;
}

bool hull_of(const PosedCamera& camera, const Cuboid& b, std::vector<cv::Point2f>& hull,
             std::vector<cv::Point2f>& top) {
  const auto corners = cuboid_corners(b);
  const std::vector<cv::Point3d> points(corners.begin(), corners.end());
  if (!projected_hull(camera, points, hull)) return false;
  top.clear();
  for (size_t k = 4; k < 8; ++k) {
    const auto q = camera.project(corners[k]);
    top.emplace_back(float(q->x), float(q->y));
  }
  return true;
}

struct Problem {
  const PosedCamera& camera;
  const ObservedSilhouette& silhouette;
  const std::vector<cv::Point2f>& edge;  // sampled E_u
  double edge_weight;
  SilhouetteResidualOptions residual_options;

  bool residuals(const std::vector<double>& x, std::vector<double>& r) const {
    std::vector<cv::Point2f> hull, top;
    if (!hull_of(camera, from_params(x), hull, top)) return false;
    r.clear();
    append_silhouette_residuals(hull, silhouette.sampled, silhouette.distance, 8, residual_options,
                                r);
    const double cap = residual_options.cap_px > 0 ? residual_options.cap_px : 1e300;
    for (const cv::Point2f& p : edge)
      r.push_back(edge_weight * std::min(cap, std::abs(signed_distance_to_convex(top, p))));
    return true;
  }
};

}  // namespace

std::vector<cv::Point2f> project_cuboid_hull(const PosedCamera& camera, const Cuboid& cuboid) {
  std::vector<cv::Point2f> hull, top;
  if (!hull_of(camera, cuboid, hull, top)) return {};
  return hull;
}

CuboidFitReport fit_cuboid(const PosedCamera& camera, const std::vector<cv::Point2f>& silhouette,
                           const std::vector<cv::Point2d>& upper_edge,
                           const std::vector<Cuboid>& starts, const CuboidFitOptions& options) {
  if (silhouette.size() < 8) {
    CuboidFitReport report;
    report.reason = "the silhouette is too small";
    return report;
  }
  return fit_cuboid(camera, observe_silhouette(camera, silhouette, options.max_silhouette_points),
                    upper_edge, starts, options);
}

CuboidFitReport fit_cuboid(const PosedCamera& camera, const ObservedSilhouette& silhouette,
                           const std::vector<cv::Point2d>& upper_edge,
                           const std::vector<Cuboid>& starts, const CuboidFitOptions& options) {
  CuboidFitReport report;
  if (silhouette.sampled.size() < 8 || silhouette.distance.empty() || starts.empty()) {
    report.reason = "the silhouette is too small";
    return report;
  }
  std::vector<cv::Point2f> edge;
  for (const cv::Point2d& p : upper_edge) edge.emplace_back(float(p.x), float(p.y));
  edge = undistorted(camera, edge);
  const std::vector<cv::Point2f> sampled_edge = evenly_sampled(edge, options.max_edge_points);
  const Problem problem{camera, silhouette, sampled_edge, options.edge_weight, {options.cap_px}};
  std::vector<std::vector<double>> start_params;
  for (const Cuboid& s : starts)
    start_params.push_back({s.center_in_plane.x, s.center_in_plane.y, s.yaw_rad, s.length_mm,
                            s.width_mm, s.height_mm});
  const LeastSquaresResult best = minimise_from_starts(
      [&](const std::vector<double>& x, std::vector<double>& r) { return problem.residuals(x, r); },
      start_params, {0.05, 0.05, 1e-3, 0.05, 0.05, 0.05}, options.max_iterations);
  if (!best.ok) {
    report.reason = "no start projected in front of the camera";
    return report;
  }
  Cuboid fit = from_params(best.x);
  if (fit.width_mm > fit.length_mm)
    std::swap(fit.length_mm, fit.width_mm), fit.yaw_rad += CV_PI / 2;
  fit.yaw_rad = std::fmod(std::fmod(fit.yaw_rad, CV_PI) + CV_PI, CV_PI);
  const auto rms_of = [&](const Problem& p) {
    std::vector<double> r;
    p.residuals(best.x, r);
    return std::sqrt(sum_of_squares(r) / double(std::max<size_t>(1, r.size())));
  };
  report.rms_px = rms_of(problem);
  const std::vector<cv::Point2f> no_edge;
  report.silhouette_rms_px = rms_of({camera, silhouette, no_edge, 0, {options.cap_px}});
  report.reliable = report.rms_px <= options.reliable_rms_px && fit.height_mm > 1.0;
  if (!report.reliable) report.reason = "the cuboid does not match the silhouette well";
  report.cuboid = fit;
  return report;
}

}  // namespace camruler::solid
