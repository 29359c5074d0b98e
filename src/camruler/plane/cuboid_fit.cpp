#include "camruler/plane/cuboid_fit.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler::plane {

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

struct Projector {
  cv::Matx33d k, r;
  cv::Vec3d t;
  int up;
  bool project(const cv::Point3d& p, cv::Point2f& out) const {
    const cv::Vec3d c = r * cv::Vec3d(p.x, p.y, p.z * up) + t;
    if (c[2] <= 1e-6) return false;
    const cv::Vec3d q = k * c;
    out = cv::Point2f(float(q[0] / q[2]), float(q[1] / q[2]));
    return true;
  }
};

Projector projector_of(const PlaneCalibration& cal) {
  const CameraPose& p = *cal.pose;
  return {p.camera_matrix, p.rotation_cam_from_plane, p.translation_cam_from_plane, cal.up_sign};
}

Cuboid from_params(const cv::Vec<double, 6>& x) {
  Cuboid b;
  b.center_in_plane = {x[0], x[1]};
  b.yaw_rad = x[2];
  b.length_mm = std::abs(x[3]);
  b.width_mm = std::abs(x[4]);
  b.height_mm = std::abs(x[5]);
  return b;
}

bool hull_of(const Projector& pr, const Cuboid& b, std::vector<cv::Point2f>& hull,
             std::vector<cv::Point2f>& top) {
  std::vector<cv::Point2f> pts(8);
  const auto corners = cuboid_corners(b);
  for (size_t k = 0; k < 8; ++k)
    if (!pr.project(corners[k], pts[k])) return false;
  cv::convexHull(pts, hull);
  top.assign(pts.begin() + 4, pts.end());
  return true;
}

struct Problem {
  const Projector& pr;
  const std::vector<cv::Point2f>& silhouette;  // sampled observed contour
  const std::vector<cv::Point2f>& observed_polygon;
  const std::vector<cv::Point2f>& edge;  // sampled E_u
  double edge_weight;

  bool residuals(const cv::Vec<double, 6>& x, std::vector<double>& r) const {
    std::vector<cv::Point2f> hull, top;
    if (!hull_of(pr, from_params(x), hull, top)) return false;
    r.clear();
    for (const cv::Point2f& p : silhouette) r.push_back(cv::pointPolygonTest(hull, p, true));
    const double vertex_weight = std::sqrt(double(silhouette.size()) / 8.0) * 0.5;
    for (const cv::Point2f& v : hull)
      r.push_back(vertex_weight * cv::pointPolygonTest(observed_polygon, v, true));
    // The hull's vertex count changes with the view; keep the residual vector's length fixed.
    for (size_t k = hull.size(); k < 8; ++k) r.push_back(0);
    for (const cv::Point2f& p : edge)
      r.push_back(edge_weight * std::abs(cv::pointPolygonTest(top, p, true)));
    return true;
  }
};

double cost_of(const std::vector<double>& r) {
  double s = 0;
  for (double v : r) s += v * v;
  return s;
}

template <typename T>
std::vector<T> subsample(const std::vector<T>& v, int max_count) {
  if (int(v.size()) <= max_count) return v;
  std::vector<T> out;
  const double step = double(v.size()) / max_count;
  for (int k = 0; k < max_count; ++k) out.push_back(v[size_t(k * step)]);
  return out;
}

}  // namespace

std::vector<cv::Point2f> project_cuboid_hull(const PlaneCalibration& cal, const Cuboid& cuboid) {
  std::vector<cv::Point2f> hull, top;
  if (!cal.pose || !hull_of(projector_of(cal), cuboid, hull, top)) return {};
  return hull;
}

CuboidFitReport fit_cuboid(const PlaneCalibration& cal, const std::vector<cv::Point>& silhouette_px,
                           const std::vector<cv::Point2d>& upper_edge,
                           const std::vector<Cuboid>& starts, const CuboidFitOptions& options) {
  CuboidFitReport report;
  if (!cal.pose) {
    report.reason = "the camera pose is unknown";
    return report;
  }
  if (silhouette_px.size() < 8 || starts.empty()) {
    report.reason = "the silhouette is too small";
    return report;
  }
  const Projector pr = projector_of(cal);
  std::vector<cv::Point2f> contour(silhouette_px.begin(), silhouette_px.end());
  std::vector<cv::Point2f> edge;
  for (const cv::Point2d& p : upper_edge) edge.emplace_back(float(p.x), float(p.y));
  if (!cal.pose->distortion.empty()) {
    auto und = [&](std::vector<cv::Point2f>& v) {
      if (v.empty()) return;
      cv::undistortPoints(v, v, cv::Mat(pr.k), cal.pose->distortion, cv::noArray(), cv::Mat(pr.k));
    };
    und(contour);
    und(edge);
  }
  // Contour points are the centres of the silhouette's boundary pixels: half a pixel inside.
  // The polygon through them is what the hull is compared with.
  const std::vector<cv::Point2f> sampled = subsample(contour, options.max_silhouette_points);
  const std::vector<cv::Point2f> sampled_edge = subsample(edge, options.max_edge_points);
  const Problem problem{pr, sampled, contour, sampled_edge, options.edge_weight};

  double best_cost = 1e300;
  cv::Vec<double, 6> best_x;
  const double steps[6] = {0.05, 0.05, 1e-3, 0.05, 0.05, 0.05};
  for (const Cuboid& start : starts) {
    cv::Vec<double, 6> x(start.center_in_plane.x, start.center_in_plane.y, start.yaw_rad,
                         start.length_mm, start.width_mm, start.height_mm);
    std::vector<double> r;
    if (!problem.residuals(x, r)) continue;
    double cost = cost_of(r), lambda = 1e-2;
    for (int iter = 0; iter < options.max_iterations; ++iter) {
      const int n = int(r.size());
      cv::Mat j(n, 6, CV_64F);
      bool ok = true;
      for (int p = 0; p < 6 && ok; ++p) {
        cv::Vec<double, 6> xp = x, xm = x;
        xp[p] += steps[p];
        xm[p] -= steps[p];
        std::vector<double> rp, rm;
        ok = problem.residuals(xp, rp) && problem.residuals(xm, rm);
        for (int i = 0; ok && i < n; ++i)
          j.at<double>(i, p) = (rp[size_t(i)] - rm[size_t(i)]) / (2 * steps[p]);
      }
      if (!ok) break;
      const cv::Mat rv(n, 1, CV_64F, r.data());
      const cv::Mat jtj = j.t() * j, jtr = j.t() * rv;
      bool improved = false;
      for (int tries = 0; tries < 8; ++tries) {
        cv::Mat a = jtj.clone();
        for (int p = 0; p < 6; ++p) a.at<double>(p, p) *= (1 + lambda), a.at<double>(p, p) += 1e-9;
        cv::Mat delta;
        if (!cv::solve(a, -jtr, delta, cv::DECOMP_CHOLESKY)) break;
        cv::Vec<double, 6> xn = x;
        for (int p = 0; p < 6; ++p) xn[p] += delta.at<double>(p);
        std::vector<double> rn;
        if (problem.residuals(xn, rn) && cost_of(rn) < cost) {
          const double gain = cost - cost_of(rn);
          x = xn, r = rn, cost = cost_of(rn);
          lambda = std::max(1e-7, lambda * 0.3);
          improved = true;
          if (gain < 1e-9 * (1 + cost)) iter = options.max_iterations;
          break;
        }
        lambda *= 10;
      }
      if (!improved) break;
    }
    if (cost < best_cost) best_cost = cost, best_x = x;
  }
  if (best_cost >= 1e300) {
    report.reason = "no start projected in front of the camera";
    return report;
  }
  Cuboid fit = from_params(best_x);
  if (fit.width_mm > fit.length_mm)
    std::swap(fit.length_mm, fit.width_mm), fit.yaw_rad += CV_PI / 2;
  fit.yaw_rad = std::fmod(std::fmod(fit.yaw_rad, CV_PI) + CV_PI, CV_PI);
  std::vector<double> r;
  problem.residuals(best_x, r);
  report.rms_px = std::sqrt(cost_of(r) / double(std::max<size_t>(1, r.size())));
  report.reliable = report.rms_px <= options.reliable_rms_px && fit.height_mm > 1.0;
  if (!report.reliable) report.reason = "the cuboid does not match the silhouette well";
  report.cuboid = fit;
  return report;
}

}  // namespace camruler::plane
