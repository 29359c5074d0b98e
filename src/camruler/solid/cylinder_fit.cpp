#include "camruler/solid/cylinder_fit.h"

#include "camruler/solid/convex_silhouette.h"
#include "camruler/solid/least_squares.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace camruler::solid {

std::vector<cv::Point3d> rim_points(const StandingCylinder& c, int per_rim) {
  std::vector<cv::Point3d> out;
  for (double z : {0.0, c.height_mm})
    for (int k = 0; k < per_rim; ++k) {
      const double a = 2 * CV_PI * k / per_rim;
      out.emplace_back(c.center_in_plane.x + c.radius_mm * std::cos(a),
                       c.center_in_plane.y + c.radius_mm * std::sin(a), z);
    }
  return out;
}

std::vector<cv::Point3d> rim_points(const LyingCylinder& c, int per_rim) {
  const cv::Point2d axis(std::cos(c.yaw_rad), std::sin(c.yaw_rad)), across(-axis.y, axis.x);
  std::vector<cv::Point3d> out;
  for (double end : {-0.5, 0.5}) {
    const cv::Point2d centre = c.center_in_plane + axis * (end * c.length_mm);
    for (int k = 0; k < per_rim; ++k) {
      const double a = 2 * CV_PI * k / per_rim;
      const cv::Point2d p = centre + across * (c.radius_mm * std::cos(a));
      out.emplace_back(p.x, p.y, c.radius_mm * (1 + std::sin(a)));
    }
  }
  return out;
}

namespace {

// The shared part of both fits: the solid's points from its parameters, fitted to the silhouette.
struct SilhouetteProblem {
  const PosedCamera& camera;
  const ObservedSilhouette& silhouette;
  std::function<std::vector<cv::Point3d>(const std::vector<double>&)> points;
  size_t vertex_slots;

  bool residuals(const std::vector<double>& x, double cap, std::vector<double>& r) const {
    std::vector<cv::Point2f> hull;
    if (!projected_hull(camera, points(x), hull)) return false;
    r.clear();
    append_silhouette_residuals(hull, silhouette.sampled, silhouette.distance, vertex_slots, {cap},
                                r);
    return true;
  }
};

struct SolvedParams {
  std::vector<double> x;
  double rms_px = 0;
};

// Plain least squares from every start, then the best refined with capped residuals.
std::optional<SolvedParams> solve(const SilhouetteProblem& problem,
                                  const std::vector<std::vector<double>>& starts,
                                  const std::vector<double>& steps,
                                  const CylinderFitOptions& options) {
  const auto with_cap = [&](double cap) {
    return [&problem, cap](const std::vector<double>& x, std::vector<double>& r) {
      return problem.residuals(x, cap, r);
    };
  };
  LeastSquaresResult best =
      minimise_from_starts(with_cap(0), starts, steps, options.max_iterations);
  if (!best.ok) return std::nullopt;
  if (options.cap_px > 0) {
    const LeastSquaresResult refined =
        minimise_from_starts(with_cap(options.cap_px), {best.x}, steps, options.max_iterations);
    if (refined.ok) best.x = refined.x;
  }
  std::vector<double> r;
  problem.residuals(best.x, options.cap_px, r);
  return SolvedParams{best.x, std::sqrt(sum_of_squares(r) / double(std::max<size_t>(1, r.size())))};
}

SilhouetteProblem problem_for(const PosedCamera& camera, const ObservedSilhouette& silhouette,
                              const CylinderFitOptions& options) {
  return {camera, silhouette, {}, size_t(2 * options.points_per_rim)};
}

bool usable(const ObservedSilhouette& silhouette) {
  return silhouette.sampled.size() >= 8 && !silhouette.distance.empty();
}

StandingCylinder standing_from(const std::vector<double>& x) {
  return {{x[0], x[1]}, std::abs(x[2]), std::abs(x[3])};
}

LyingCylinder lying_from(const std::vector<double>& x) {
  return {{x[0], x[1]}, x[2], std::abs(x[3]), std::abs(x[4])};
}

}  // namespace

CylinderFitReport<StandingCylinder> fit_standing_cylinder(
    const PosedCamera& camera, const std::vector<cv::Point2f>& silhouette,
    const std::vector<StandingCylinder>& starts, const CylinderFitOptions& options) {
  if (silhouette.size() < 8) return {};
  return fit_standing_cylinder(
      camera, observe_silhouette(camera, silhouette, options.max_silhouette_points), starts,
      options);
}

CylinderFitReport<LyingCylinder> fit_lying_cylinder(const PosedCamera& camera,
                                                    const std::vector<cv::Point2f>& silhouette,
                                                    const std::vector<LyingCylinder>& starts,
                                                    const CylinderFitOptions& options) {
  if (silhouette.size() < 8) return {};
  return fit_lying_cylinder(camera,
                            observe_silhouette(camera, silhouette, options.max_silhouette_points),
                            starts, options);
}

CylinderFitReport<StandingCylinder> fit_standing_cylinder(
    const PosedCamera& camera, const ObservedSilhouette& silhouette,
    const std::vector<StandingCylinder>& starts, const CylinderFitOptions& options) {
  CylinderFitReport<StandingCylinder> report;
  if (!usable(silhouette) || starts.empty()) return report;
  SilhouetteProblem problem = problem_for(camera, silhouette, options);
  problem.points = [&](const std::vector<double>& x) {
    return rim_points(standing_from(x), options.points_per_rim);
  };
  std::vector<std::vector<double>> x0;
  for (const auto& s : starts)
    x0.push_back({s.center_in_plane.x, s.center_in_plane.y, s.radius_mm, s.height_mm});
  const auto solved = solve(problem, x0, {0.05, 0.05, 0.05, 0.05}, options);
  if (!solved) return report;
  report.cylinder = standing_from(solved->x);
  report.rms_px = solved->rms_px;
  return report;
}

CylinderFitReport<LyingCylinder> fit_lying_cylinder(const PosedCamera& camera,
                                                    const ObservedSilhouette& silhouette,
                                                    const std::vector<LyingCylinder>& starts,
                                                    const CylinderFitOptions& options) {
  CylinderFitReport<LyingCylinder> report;
  if (!usable(silhouette) || starts.empty()) return report;
  SilhouetteProblem problem = problem_for(camera, silhouette, options);
  problem.points = [&](const std::vector<double>& x) {
    return rim_points(lying_from(x), options.points_per_rim);
  };
  std::vector<std::vector<double>> x0;
  for (const auto& s : starts)
    x0.push_back({s.center_in_plane.x, s.center_in_plane.y, s.yaw_rad, s.radius_mm, s.length_mm});
  const auto solved = solve(problem, x0, {0.05, 0.05, 1e-3, 0.05, 0.05}, options);
  if (!solved) return report;
  LyingCylinder c = lying_from(solved->x);
  c.yaw_rad = std::fmod(std::fmod(c.yaw_rad, CV_PI) + CV_PI, CV_PI);
  report.cylinder = c;
  report.rms_px = solved->rms_px;
  return report;
}

}  // namespace camruler::solid
