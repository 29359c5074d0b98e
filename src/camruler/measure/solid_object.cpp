#include "camruler/measure/solid_object.h"

#include "camruler/core/enum_names.h"

#include "camruler/solid/convex_silhouette.h"
#include "camruler/solid/cuboid_fit.h"
#include "camruler/solid/cylinder_fit.h"
#include "camruler/solid/face_segmentation.h"
#include "camruler/solid/least_squares.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

namespace camruler::measure {

const char* solid_shape_name(SolidShape shape) {
  switch (shape) {
    case SolidShape::kBox:
      return "box";
    case SolidShape::kStandingCylinder:
      return "cylinder_standing";
    case SolidShape::kLyingCylinder:
      return "cylinder_lying";
    case SolidShape::kOther:
      return "other";
  }
  return "other";
}

std::optional<SolidShape> parse_solid_shape(std::string_view name) {
  constexpr SolidShape kAll[] = {SolidShape::kBox, SolidShape::kStandingCylinder,
                                 SolidShape::kLyingCylinder, SolidShape::kOther};
  return parse_by_name(name, kAll, solid_shape_name);
}

namespace {

// Heights at which the silhouette's footprint makes a start: from a card box to a bottle.
constexpr double kStartHeightsMm[] = {5, 20, 50, 100, 180};

std::vector<cv::Point2f> as_float(const std::vector<cv::Point2d>& v) {
  return {v.begin(), v.end()};
}

// The plane point below image point p at `height_mm` (the ray through p meets that height).
std::optional<cv::Point2d> plane_point_at_height(const solid::PosedCamera& camera,
                                                 const cv::Point2d& p, double height_mm) {
  const cv::Matx33d rt = camera.rotation_cam_from_plane.t();
  const cv::Vec3d ray = rt * (camera.camera_matrix.inv() * cv::Vec3d(p.x, p.y, 1));
  const cv::Point3d eye = camera.centre_up();
  const double dz = ray[2] * camera.up_sign;
  if (std::abs(dz) < 1e-12) return std::nullopt;
  const double t = (height_mm - eye.z) / dz;
  if (t <= 0) return std::nullopt;
  return cv::Point2d(eye.x + t * ray[0], eye.y + t * ray[1]);
}

// What the silhouette can be at `height_mm`: the part of the plane inside both its footprint on
// the plane and its footprint raised to that height (footprint_correction.h, with convex hulls).
std::optional<cv::RotatedRect> footprint_at_height(const std::vector<cv::Point2d>& contour,
                                                   const PlaneHomography& sheet_from_image,
                                                   const solid::PosedCamera& camera,
                                                   double height_mm) {
  std::vector<cv::Point2f> base = as_float(sheet_from_image.map(contour)), top;
  for (const cv::Point2d& p : contour) {
    const auto q = plane_point_at_height(camera, p, height_mm);
    if (!q) return std::nullopt;
    top.emplace_back(float(q->x), float(q->y));
  }
  std::vector<cv::Point2f> base_hull, top_hull, both;
  cv::convexHull(base, base_hull);
  cv::convexHull(top, top_hull);
  if (cv::intersectConvexConvex(base_hull, top_hull, both) <= 1 || both.size() < 3)
    return std::nullopt;
  return cv::minAreaRect(both);
}

// Unit image direction of the plane's normal at plane point `at`; nullopt when it has none.
std::optional<cv::Point2d> up_in_image(const solid::PosedCamera& camera, const cv::Point2d& at) {
  const auto base = camera.project({at.x, at.y, 0}), raised = camera.project({at.x, at.y, 10});
  if (!base || !raised || cv::norm(*raised - *base) < 1e-3) return std::nullopt;
  return (*raised - *base) * (1.0 / cv::norm(*raised - *base));
}

cv::Point2d centroid_of(const std::vector<cv::Point2d>& contour) {
  cv::Point2d c(0, 0);
  for (const auto& p : contour) c += p;
  return c * (1.0 / double(std::max<size_t>(1, contour.size())));
}

// The silhouette split into top face and visible sides (solid/face_segmentation.h).
solid::FaceSegmentation faces_of(const cv::Mat& bgr, const std::vector<cv::Point2d>& contour,
                                 const cv::Point2d& up) {
  std::vector<cv::Point> polygon;
  for (const auto& p : contour) polygon.emplace_back(int(std::lround(p.x)), int(std::lround(p.y)));
  const cv::Rect roi = (cv::boundingRect(polygon) + cv::Size(8, 8) - cv::Point(4, 4)) &
                       cv::Rect(0, 0, bgr.cols, bgr.rows);
  solid::FaceSegmentation faces;
  if (roi.area() < 64) return faces;
  for (auto& p : polygon) p -= roi.tl();
  cv::Mat mask = cv::Mat::zeros(roi.size(), CV_8U);
  cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(255));
  return solid::segment_faces(bgr(roi), mask, roi.tl(), up, {});
}

// Angle between the plane's normal and the ray to the silhouette's centre.
double view_angle_deg(const std::vector<cv::Point2d>& contour,
                      const PlaneHomography& sheet_from_image, const solid::PosedCamera& camera) {
  const cv::Point2d at = sheet_from_image(centroid_of(contour));
  const cv::Point3d eye = camera.centre_up();
  const cv::Vec3d ray(eye.x - at.x, eye.y - at.y, eye.z);
  return std::acos(std::clamp(std::abs(ray[2]) / cv::norm(ray), 0.0, 1.0)) * 180 / CV_PI;
}

double diagonal_px(const std::vector<cv::Point2d>& contour) {
  const cv::Rect2f box = cv::boundingRect(as_float(contour));
  return std::hypot(box.width, box.height);
}

std::vector<cv::Point2d> projected_loop(const solid::PosedCamera& camera,
                                        const std::vector<cv::Point3d>& points) {
  std::vector<cv::Point2d> out;
  for (const auto& p : points)
    if (auto q = camera.project(p)) out.push_back(*q);
  if (!out.empty()) out.push_back(out.front());
  return out;
}

struct Candidate {
  SolidMeasurement solid;
  double rms_px = 1e300;
};

// The silhouette fit, plain then capped; `upper_edge` may be empty.
std::optional<solid::CuboidFitReport> fit_box(const solid::ObservedSilhouette& silhouette,
                                              const std::vector<cv::Point2d>& upper_edge,
                                              const std::vector<solid::Cuboid>& starts,
                                              const solid::PosedCamera& camera, double cap_px) {
  solid::CuboidFitOptions options;
  auto fit = solid::fit_cuboid(camera, silhouette, upper_edge, starts, options);
  if (!fit.cuboid) return std::nullopt;
  options.cap_px = cap_px;
  auto refined = solid::fit_cuboid(camera, silhouette, upper_edge, {*fit.cuboid}, options);
  if (refined.cuboid) fit = refined;
  return fit;
}

Candidate box_candidate(const solid::ObservedSilhouette& silhouette,
                        const std::vector<cv::Point2d>& upper_edge,
                        const std::vector<solid::Cuboid>& starts, const solid::PosedCamera& camera,
                        double cap_px) {
  Candidate c;
  auto found = fit_box(silhouette, {}, starts, camera, cap_px);
  if (!found) return c;
  // The top face's edge (from the colour split, which a printed or evenly lit box fools) is
  // kept only where it leaves the silhouette's match about as good: then it pins the height
  // better than the outline; else it is a wrong split.
  if (!upper_edge.empty()) {
    const auto with_edge = fit_box(silhouette, upper_edge, {*found->cuboid}, camera, cap_px);
    if (with_edge && with_edge->silhouette_rms_px <=
                         std::max(1.25 * found->silhouette_rms_px, found->silhouette_rms_px + 0.3))
      found = with_edge;
  }
  const solid::CuboidFitReport& fit = *found;
  const solid::Cuboid& b = *fit.cuboid;
  SolidMeasurement& s = c.solid;
  s.shape = SolidShape::kBox;
  s.length_mm = b.length_mm, s.width_mm = b.width_mm, s.height_mm = b.height_mm;
  s.yaw_deg = b.yaw_rad * 180 / CV_PI;
  s.center_in_sheet = b.center_in_plane;
  const auto corners = solid::cuboid_corners(b);
  std::vector<cv::Point3d> bottom(corners.begin(), corners.begin() + 4),
      top(corners.begin() + 4, corners.end());
  for (const auto& p : bottom) s.footprint_in_sheet.emplace_back(p.x, p.y);
  s.wireframe_in_image = {projected_loop(camera, bottom), projected_loop(camera, top)};
  for (size_t k = 0; k < 4; ++k)
    s.wireframe_in_image.push_back(projected_loop(camera, {bottom[k], top[k]}));
  c.rms_px = s.rms_px = fit.silhouette_rms_px;
  return c;
}

std::vector<cv::Point2d> circle_polygon(const cv::Point2d& centre, double radius) {
  std::vector<cv::Point2d> out;
  for (int k = 0; k < 72; ++k) {
    const double a = 2 * CV_PI * k / 72;
    out.push_back(centre + radius * cv::Point2d(std::cos(a), std::sin(a)));
  }
  return out;
}

// Both cylinder fits take the same options; only the robust cap changes with the object.
solid::CylinderFitOptions cylinder_fit_options(double cap_px) {
  solid::CylinderFitOptions options;
  options.cap_px = cap_px;
  return options;
}

// A cylinder is drawn as its two rims (`rims`: the first rim's points, then the second's).
std::vector<std::vector<cv::Point2d>> rim_wireframe(const solid::PosedCamera& camera,
                                                    const std::vector<cv::Point3d>& rims) {
  const auto half = rims.begin() + std::ptrdiff_t(rims.size() / 2);
  return {projected_loop(camera, {rims.begin(), half}), projected_loop(camera, {half, rims.end()})};
}

Candidate standing_candidate(const solid::ObservedSilhouette& silhouette,
                             const std::vector<solid::StandingCylinder>& starts,
                             const solid::PosedCamera& camera, double cap_px) {
  Candidate c;
  const auto fit =
      solid::fit_standing_cylinder(camera, silhouette, starts, cylinder_fit_options(cap_px));
  if (!fit.cylinder) return c;
  const solid::StandingCylinder& y = *fit.cylinder;
  SolidMeasurement& s = c.solid;
  s.shape = SolidShape::kStandingCylinder;
  s.diameter_mm = s.length_mm = s.width_mm = 2 * y.radius_mm;
  s.height_mm = y.height_mm;
  s.center_in_sheet = y.center_in_plane;
  s.footprint_in_sheet = circle_polygon(y.center_in_plane, y.radius_mm);
  s.wireframe_in_image = rim_wireframe(camera, solid::rim_points(y, 48));
  c.rms_px = s.rms_px = fit.rms_px;
  return c;
}

Candidate lying_candidate(const solid::ObservedSilhouette& silhouette,
                          const std::vector<solid::LyingCylinder>& starts,
                          const solid::PosedCamera& camera, double cap_px) {
  Candidate c;
  const auto fit =
      solid::fit_lying_cylinder(camera, silhouette, starts, cylinder_fit_options(cap_px));
  if (!fit.cylinder) return c;
  const solid::LyingCylinder& y = *fit.cylinder;
  SolidMeasurement& s = c.solid;
  s.shape = SolidShape::kLyingCylinder;
  s.diameter_mm = s.width_mm = s.height_mm = 2 * y.radius_mm;
  s.length_mm = y.length_mm;
  s.yaw_deg = y.yaw_rad * 180 / CV_PI;
  s.center_in_sheet = y.center_in_plane;
  const cv::Point2d axis(std::cos(y.yaw_rad), std::sin(y.yaw_rad)), across(-axis.y, axis.x);
  for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
    s.footprint_in_sheet.push_back(y.center_in_plane + axis * (a * y.length_mm / 2) +
                                   across * (b * y.radius_mm));
  s.wireframe_in_image = rim_wireframe(camera, solid::rim_points(y, 48));
  c.rms_px = s.rms_px = fit.rms_px;
  return c;
}

// How well the best flat (rounded) rectangle or ellipse on the plane explains the silhouette:
// what a solid must beat, since a box or a can seen from straight above also looks like one,
// with any height.
double flat_rms_px(const solid::ObservedSilhouette& silhouette, const solid::PosedCamera& camera,
                   const std::vector<solid::Cuboid>& boxes, double cap_px) {
  const auto fit =
      [&](const std::function<std::vector<cv::Point3d>(const std::vector<double>&)>& points,
          const std::vector<std::vector<double>>& starts, std::vector<double> steps, size_t slots) {
        const auto residuals_capped_at = [&](double cap) -> solid::ResidualFunction {
          return [&, cap](const std::vector<double>& x, std::vector<double>& r) {
            std::vector<cv::Point2f> hull;
            if (!solid::projected_hull(camera, points(x), hull)) return false;
            r.clear();
            solid::append_silhouette_residuals(hull, silhouette.sampled, silhouette.distance, slots,
                                               {cap}, r);
            return true;
          };
        };
        // Plain least squares first (capped residuals give no pull from far off), then capped.
        auto best = solid::minimise_from_starts(residuals_capped_at(0), starts, steps, 60);
        if (!best.ok) return 1e300;
        const auto residuals = residuals_capped_at(cap_px);
        const auto refined = solid::minimise_from_starts(residuals, {best.x}, steps, 60);
        if (refined.ok) best = refined;
        std::vector<double> r;
        residuals(best.x, r);
        return std::sqrt(solid::sum_of_squares(r) / double(std::max<size_t>(1, r.size())));
      };
  std::vector<std::vector<double>> rect_starts, ellipse_starts;
  for (const solid::Cuboid& b : boxes) {
    rect_starts.push_back({b.center_in_plane.x, b.center_in_plane.y, b.yaw_rad, b.length_mm,
                           b.width_mm, 0.05 * b.width_mm});
    ellipse_starts.push_back(
        {b.center_in_plane.x, b.center_in_plane.y, b.yaw_rad, 0.5 * b.length_mm, 0.5 * b.width_mm});
  }
  // A rounded rectangle (a card, a phone); corner radius 0 is a plain rectangle.
  const double rect = fit(
      [](const std::vector<double>& x) {
        const double l = std::abs(x[3]) / 2, w = std::abs(x[4]) / 2;
        const double r = std::min(std::abs(x[5]), std::min(l, w));
        const cv::Point2d u(std::cos(x[2]), std::sin(x[2])), v(-u.y, u.x);
        std::vector<cv::Point3d> points;
        for (int corner = 0; corner < 4; ++corner) {
          const double sx = corner == 0 || corner == 3 ? 1 : -1, sy = corner < 2 ? 1 : -1;
          const cv::Point2d centre = u * (sx * (l - r)) + v * (sy * (w - r));
          for (int k = 0; k <= 8; ++k) {
            const double a = CV_PI / 2 * (corner + k / 8.0);
            const cv::Point2d p =
                cv::Point2d(x[0], x[1]) + centre + (u * std::cos(a) + v * std::sin(a)) * r;
            points.emplace_back(p.x, p.y, 0);
          }
        }
        return points;
      },
      rect_starts, {0.05, 0.05, 1e-3, 0.05, 0.05, 0.05}, 36);
  const double ellipse = fit(
      [](const std::vector<double>& x) {
        const cv::Point2d u(std::cos(x[2]), std::sin(x[2])), v(-u.y, u.x);
        std::vector<cv::Point3d> points;
        for (int k = 0; k < 36; ++k) {
          const double a = 2 * CV_PI * k / 36;
          const cv::Point2d p = cv::Point2d(x[0], x[1]) + u * (std::abs(x[3]) * std::cos(a)) +
                                v * (std::abs(x[4]) * std::sin(a));
          points.emplace_back(p.x, p.y, 0);
        }
        return points;
      },
      ellipse_starts, {0.05, 0.05, 1e-3, 0.05, 0.05}, 36);
  return std::min(rect, ellipse);
}

}  // namespace

std::optional<double> height_upper_bound(const std::vector<cv::Point2d>& contour,
                                         const PlaneHomography& sheet_from_image,
                                         const solid::PosedCamera& camera) {
  if (contour.size() < 3) return std::nullopt;
  const auto up = up_in_image(camera, sheet_from_image(centroid_of(contour)));
  if (!up) return std::nullopt;
  const auto along = [&](const cv::Point2d& p) { return p.dot(*up); };
  const auto [low, high] = std::minmax_element(
      contour.begin(), contour.end(),
      [&](const cv::Point2d& a, const cv::Point2d& b) { return along(a) < along(b); });
  const cv::Point2d foot = sheet_from_image(*low);
  const double target = along(*high);
  double lo = 0, hi = 2000;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    const auto q = camera.project({foot.x, foot.y, mid});
    if (q && along(*q) < target)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

SolidCandidates fit_solid_candidates(const cv::Mat& bgr, const std::vector<cv::Point2d>& contour,
                                     const PlaneHomography& sheet_from_image,
                                     const solid::PosedCamera& camera,
                                     const SolidFitOptions& options) {
  SolidCandidates out;
  if (contour.size() < 8) return out;
  std::vector<solid::Cuboid> boxes;
  std::vector<solid::StandingCylinder> standing;
  std::vector<solid::LyingCylinder> lying;
  for (double h : kStartHeightsMm) {
    const auto r = footprint_at_height(contour, sheet_from_image, camera, h);
    if (!r) continue;
    const cv::Point2d centre(r->center);
    const double length = std::max(r->size.width, r->size.height);
    const double width = std::min(r->size.width, r->size.height);
    const double yaw = (r->size.width >= r->size.height ? r->angle : r->angle + 90) * CV_PI / 180;
    boxes.push_back({centre, yaw, length, width, h});
    standing.push_back({centre, 0.25 * (length + width), h});
    lying.push_back({centre, yaw, 0.5 * width, length});
  }
  if (boxes.empty()) return out;
  // Prepared once for every fit: the outline's distance field and its sampled points.
  const solid::ObservedSilhouette silhouette = solid::observe_silhouette(
      camera, as_float(contour), solid::CylinderFitOptions{}.max_silhouette_points);
  const double diagonal = diagonal_px(contour);
  const double cap = std::max(3.0, options.cap_share * diagonal);
  out.max_rms_px = std::max(options.min_rms_px, options.max_rms_share * diagonal);
  out.view_deg = view_angle_deg(contour, sheet_from_image, camera);
  const std::vector<solid::Cuboid> flat_starts(boxes.begin(), boxes.begin() + 1);
  out.flat_rms_px = flat_rms_px(silhouette, camera, flat_starts, cap);
  const auto up = up_in_image(camera, sheet_from_image(centroid_of(contour)));
  const solid::FaceSegmentation faces =
      up ? faces_of(bgr, contour, *up) : solid::FaceSegmentation{};
  // The top face's edge to the sides pins a box's height where the silhouette alone cannot.
  const std::vector<cv::Point2d> upper_edge =
      faces.has_visible_side ? faces.upper_edge : std::vector<cv::Point2d>{};
  const auto kept = [](Candidate c) {
    return c.rms_px < 1e300 ? std::optional<SolidMeasurement>(c.solid) : std::nullopt;
  };
  out.box = kept(box_candidate(silhouette, upper_edge, boxes, camera, cap));
  out.standing = kept(standing_candidate(silhouette, standing, camera, cap));
  out.lying = kept(lying_candidate(silhouette, lying, camera, cap));
  return out;
}

std::optional<SolidMeasurement> choose_solid(const SolidCandidates& candidates,
                                             const std::vector<cv::Point2d>& contour,
                                             const PlaneHomography& sheet_from_image,
                                             const solid::PosedCamera& camera,
                                             const SolidFitOptions& options) {
  const SolidMeasurement* best = candidates.box ? &*candidates.box : nullptr;
  // A cylinder is preferred unless the box matches clearly better: a box can mimic a cylinder's
  // outline with its corners, never the other way round.
  for (const auto* c : {&candidates.standing, &candidates.lying}) {
    if (!*c) continue;
    const double bar = !best                             ? 1e300
                       : best->shape == SolidShape::kBox ? 1.1 * best->rms_px
                                                         : best->rms_px;
    if ((*c)->rms_px < bar) best = &**c;
  }
  if (!best) return std::nullopt;
  const double max_rms = candidates.max_rms_px;
  const bool solid_fits = best->rms_px <= max_rms && best->height_mm >= options.min_height_mm;
  // A solid must explain the silhouette clearly better than a flat rectangle or ellipse does:
  // a flat ellipse looks like a can, a lying cylinder like a flat rounded rectangle (a card, a
  // phone) at any angle, and seen from straight above a box of any height looks like a flat
  // rectangle (there the bar is higher, and a lying cylinder is not told from a card at all).
  const bool from_above = candidates.view_deg < options.oblique_deg;
  const bool is_lying = best->shape == SolidShape::kLyingCylinder;
  const double ratio = from_above ? options.flat_rms_ratio
                       : is_lying ? options.lying_flat_rms_ratio
                                  : options.oblique_flat_rms_ratio;
  if (solid_fits && best->rms_px <= ratio * candidates.flat_rms_px && !(from_above && is_lying))
    return *best;
  if (best->rms_px <= max_rms || candidates.flat_rms_px <= max_rms)
    return std::nullopt;  // explained as flat
  SolidMeasurement other;
  other.shape = SolidShape::kOther;
  other.rms_px = best->rms_px;
  other.height_upper_bound = true;
  other.height_mm = height_upper_bound(contour, sheet_from_image, camera).value_or(0);
  return other;
}

std::optional<SolidMeasurement> measure_solid(const cv::Mat& bgr,
                                              const std::vector<cv::Point2d>& contour,
                                              const PlaneHomography& sheet_from_image,
                                              const solid::PosedCamera& camera,
                                              const SolidFitOptions& options) {
  const SolidCandidates candidates =
      fit_solid_candidates(bgr, contour, sheet_from_image, camera, options);
  return choose_solid(candidates, contour, sheet_from_image, camera, options);
}

}  // namespace camruler::measure
