#include "camruler/stereo/object_extent.h"

#include "camruler/stereo/box_occlusion.h"

#include <algorithm>
#include <cmath>

namespace camruler::stereo {

namespace {

// A plane up . p = level with up the unit normal pointing away from the ground.
struct GroundPlane {
  cv::Vec3d up;
  double level = 0;
};

// The region's cells as 3D points (camera frame, mm), split into the box's and the strip's.
struct RegionPoints {
  std::vector<cv::Point3f> in_box, below_box;
};

bool inside_any(const std::vector<cv::Rect2d>& rects, double u, double v) {
  for (const cv::Rect2d& r : rects)
    if (u + 0.5 >= r.x && u + 0.5 < r.x + r.width && v + 0.5 >= r.y && v + 0.5 < r.y + r.height)
      return true;
  return false;
}

RegionPoints triangulate(const RegionDisparity& rd, const cv::Rect2d& box,
                         const DistanceModel& model, const cv::Point2d& principal,
                         const std::vector<cv::Rect2d>& nearer) {
  // One model evaluation per distinct disparity value (SGBM's 1/16 px steps), not per pixel.
  double max_raw = 0;
  cv::minMaxLoc(rd.raw, nullptr, &max_raw);
  const int span = std::max(0, int(max_raw) - rd.invalid_below + 1);
  std::vector<std::optional<SizeEstimate>> per_value(static_cast<size_t>(span));
  std::vector<bool> done(static_cast<size_t>(span), false);
  RegionPoints out;
  for (int row = 0; row < rd.raw.rows; ++row) {
    const double v = rd.row_y(row);
    for (int col = 0; col < rd.raw.cols; ++col) {
      if (!rd.valid(row, col)) continue;
      const double u = rd.column_x(col);
      if (inside_any(nearer, u, v)) continue;
      const size_t k = size_t(rd.raw.at<int16_t>(row, col) - rd.invalid_below);
      if (!done[k]) {
        per_value[k] = model.estimate(rd.at(row, col), 1, 1);  // mm per pixel at that depth
        done[k] = true;
      }
      const auto& e = per_value[k];
      if (!e || !(e->distance_mm > 0)) continue;
      const cv::Point3f p(float((u - principal.x) * e->width_mm),
                          float((v - principal.y) * e->height_mm), float(e->distance_mm));
      const bool box_column = u + 0.5 >= box.x && u + 0.5 < box.x + box.width;
      if (v + 0.5 >= box.y + box.height)
        out.below_box.push_back(p);
      else if (box_column && v + 0.5 >= box.y)
        out.in_box.push_back(p);
    }
  }
  return out;
}

cv::Vec3d as_vec(const cv::Point3f& p) {
  return {p.x, p.y, p.z};
}

// Least-squares plane of the inliers (smallest principal direction), oriented upwards.
GroundPlane refit_plane(const std::vector<cv::Point3f>& pts, const std::vector<float>& tol,
                        const GroundPlane& first) {
  cv::Mat data(0, 3, CV_64F);
  for (size_t i = 0; i < pts.size(); ++i)
    if (std::abs(first.up.dot(as_vec(pts[i])) - first.level) < tol[i])
      data.push_back(cv::Mat(cv::Matx13d(pts[i].x, pts[i].y, pts[i].z)));
  if (data.rows < 3) return first;
  cv::PCA pca(data, cv::Mat(), cv::PCA::DATA_AS_ROW);
  cv::Vec3d n(pca.eigenvectors.at<double>(2, 0), pca.eigenvectors.at<double>(2, 1),
              pca.eigenvectors.at<double>(2, 2));
  if (n.dot(first.up) < 0) n = -n;
  const cv::Vec3d mean(pca.mean.at<double>(0), pca.mean.at<double>(1), pca.mean.at<double>(2));
  return {n, n.dot(mean)};
}

// RANSAC over the strips' points (each with how far it may lie off the plane) for the plane with
// the most inliers among those tilted at most max_tilt from the camera's vertical; nullopt when too
// few points lie on one.
std::optional<GroundPlane> fit_ground(const std::vector<cv::Point3f>& pts,
                                      const std::vector<float>& tol, double max_tilt_deg) {
  if (pts.size() < 30) return std::nullopt;
  const cv::Vec3d camera_up(0, -1, 0);
  const double min_cos = std::cos(max_tilt_deg * CV_PI / 180);
  cv::RNG rng(12345);  // fixed: the same input gives the same plane
  GroundPlane best{};
  size_t best_count = 0;
  for (int it = 0; it < 150; ++it) {
    const cv::Vec3d a = as_vec(pts[size_t(rng.uniform(0, int(pts.size())))]);
    const cv::Vec3d b = as_vec(pts[size_t(rng.uniform(0, int(pts.size())))]);
    const cv::Vec3d c = as_vec(pts[size_t(rng.uniform(0, int(pts.size())))]);
    cv::Vec3d n = (b - a).cross(c - a);
    const double len = cv::norm(n);
    if (len <= 0) continue;
    n /= len;
    if (n.dot(camera_up) < 0) n = -n;
    if (n.dot(camera_up) < min_cos) continue;
    const double level = n.dot(a);
    size_t count = 0;
    for (size_t i = 0; i < pts.size(); ++i)
      count += std::abs(n.dot(as_vec(pts[i])) - level) < tol[i];
    if (count > best_count) {
      best_count = count;
      best = {n, level};
    }
  }
  if (best_count < std::max<size_t>(20, pts.size() * 2 / 5)) return std::nullopt;
  GroundPlane plane = refit_plane(pts, tol, best);
  if (plane.up.dot(camera_up) < min_cos) return std::nullopt;
  return plane;
}

// The points whose depth lies in the run of occupied depth bins (no gap of two bins) around z0.
std::vector<cv::Point3f> connected_depth_run(const std::vector<cv::Point3f>& pts, double z0,
                                             double bin, double near_limit, double far_limit) {
  const int bins = std::clamp(int((far_limit - near_limit) / bin) + 1, 1, 4000);
  bin = (far_limit - near_limit) / bins;
  std::vector<int> count(size_t(bins), 0);
  auto bin_of = [&](double z) { return int(std::floor((z - near_limit) / bin)); };
  for (const cv::Point3f& p : pts) {
    const int k = bin_of(p.z);
    if (k >= 0 && k < bins) ++count[size_t(k)];
  }
  const int occupied = std::max(1, int(pts.size() / 500));
  int seed = std::clamp(bin_of(z0), 0, bins - 1);
  for (int r = 1; r <= 3 && count[size_t(seed)] < occupied; ++r) {
    if (seed - r >= 0 && count[size_t(seed - r)] >= occupied)
      seed -= r;
    else if (seed + r < bins && count[size_t(seed + r)] >= occupied)
      seed += r;
  }
  if (count[size_t(seed)] < occupied) return {};
  auto walk = [&](int step) {
    int k = seed, last = seed;
    for (int gap = 0; k + step >= 0 && k + step < bins && gap < 2;) {
      k += step;
      if (count[size_t(k)] >= occupied) {
        last = k;
        gap = 0;
      } else {
        ++gap;
      }
    }
    return last;
  };
  const int lo = walk(-1), hi = walk(+1);
  std::vector<cv::Point3f> kept;
  for (const cv::Point3f& p : pts) {
    const int k = bin_of(p.z);
    if (k >= lo && k <= hi) kept.push_back(p);
  }
  return kept;
}

double median_depth(const std::vector<cv::Point3f>& pts) {
  std::vector<double> z;
  z.reserve(pts.size());
  for (const cv::Point3f& p : pts) z.push_back(p.z);
  std::nth_element(z.begin(), z.begin() + long(z.size() / 2), z.end());
  return z[z.size() / 2];
}

// One object's cells triangulated, with what its distance decides: depth and off-ground noise.
struct ObjectCells {
  std::string reason;  // empty: measured
  RegionPoints pts;
  std::vector<float> below_tol;  // per strip point: how far it may lie off the ground plane
  SizeEstimate at_match;         // the box x Z / f estimate at the match's disparity
  double dz = 0;                 // depth resolution at the object
  double cell_mm = 0, slope_noise = 0;
  cv::Point2d principal, mm_per_px;  // at the match's distance
  double off_ground(const cv::Point3f& p) const { return cell_mm + slope_noise * std::abs(p.y); }
};

ObjectCells object_cells(const cv::Mat& left_gray, const cv::Mat& right_gray, const cv::Rect2d& box,
                         double disparity_px, const DistanceModel& model,
                         const cv::Point2d& principal_px, const std::vector<cv::Rect2d>& nearer,
                         const ObjectExtentOptions& options) {
  ObjectCells c;
  const auto e0 = model.estimate(disparity_px, box.width, box.height);
  const auto e1 = model.estimate(disparity_px, 1, 1);
  if (!e0 || !e1 || !(disparity_px > 0)) {
    c.reason = "the model has no distance for this disparity";
    return c;
  }
  c.at_match = *e0;
  c.principal = principal_px;
  c.mm_per_px = {e1->width_mm, e1->height_mm};
  const double z0 = e0->distance_mm;
  const double margin = options.margin_beside * box.width;
  const cv::Rect region(cv::Point(int(std::floor(box.x - margin)),
                                  int(std::floor(box.y - options.margin_beside * box.height))),
                        cv::Point(int(std::ceil(box.x + box.width + margin)),
                                  int(std::ceil(box.y + box.height * (1 + options.strip_below)))));
  const RegionDisparity rd =
      region_disparity(left_gray, right_gray, region, std::max(0.0, 0.5 * disparity_px - 2),
                       1.5 * disparity_px + 4, options.disparity);
  if (rd.empty()) {
    c.reason = "the box lies outside the image";
    return c;
  }
  c.pts = triangulate(rd, box, model, principal_px, nearer);
  // Depth resolution at the object: half a pixel of disparity at the reduced scale.
  const auto e2 = model.estimate(disparity_px + 0.5 * rd.scale, 1, 1);
  c.dz = e2 ? std::abs(z0 - e2->distance_mm) : 0.0;
  // How far a ground point may lie off its plane: a depth error moves a point along its ray,
  // nearly along the ground, so off the plane only by the ray's slope (|Y| / Z) times it, plus
  // the size of a cell at that distance.
  c.cell_mm = e1->height_mm * rd.scale;
  c.slope_noise = 1.5 * c.dz / z0;
  for (const cv::Point3f& p : c.pts.below_box) c.below_tol.push_back(float(c.off_ground(p)));
  return c;
}

// The fitted box's corners seen in the left image: mm per pixel goes as the depth (pinhole),
// from its value at the match's distance.
std::vector<cv::Point2d> image_corners(const FittedBox3d& b, const ObjectCells& c) {
  const cv::Vec3d depth_axis = b.up.cross(b.width_axis);
  std::vector<cv::Point2d> corners;
  for (double h : {-0.5, 0.5})
    for (auto [sw, sd] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      const cv::Vec3d p = b.center_mm + b.width_axis * (0.5 * sw * b.width_mm) +
                          depth_axis * (0.5 * sd * b.depth_mm) + b.up * (h * b.height_mm);
      const double ratio = std::max(1e-6, p[2] / c.at_match.distance_mm);
      corners.emplace_back(c.principal.x + p[0] / (c.mm_per_px.x * ratio),
                           c.principal.y + p[1] / (c.mm_per_px.y * ratio));
    }
  return corners;
}

// The object's points in its cells, its distance and fitted box, on the ground when known.
ObjectExtent extent_of(const ObjectCells& c, const std::optional<GroundPlane>& ground,
                       const ObjectExtentOptions& options) {
  ObjectExtent out;
  if (!c.reason.empty()) {
    out.reason = c.reason;
    return out;
  }
  out.ground_found = ground.has_value();
  const double z0 = c.at_match.distance_mm;
  const double extent = std::max(c.at_match.width_mm, c.at_match.height_mm);
  // The ground seen inside the box is not the object, and would join the depths of objects
  // behind it to the object's: it goes first.
  std::vector<cv::Point3f> above = c.pts.in_box;
  if (ground) {
    std::erase_if(above, [&](const cv::Point3f& p) {
      return ground->up.dot(as_vec(p)) - ground->level < 2 * c.off_ground(p);
    });
  }
  std::vector<cv::Point3f> object =
      connected_depth_run(above, z0, std::max(0.015 * z0, c.dz), z0 - extent, z0 + 2 * extent);
  out.points = int(object.size());
  if (out.points < options.min_points) {
    out.reason = "too few of the object's pixels have a disparity (no texture or hidden)";
    return out;
  }
  out.surface_distance_mm = median_depth(object);
  const cv::Vec3d up = ground ? ground->up : cv::Vec3d(0, -1, 0);
  out.box = fit_upright_box(object, up,
                            ground ? std::optional<double>(ground->level) : std::nullopt, c.dz);
  if (!out.box) {
    out.reason = "no box fits the object's points";
    return out;
  }
  out.corners_px = image_corners(*out.box, c);
  return out;
}

// One ground plane under all the objects (a table, a road): their strips pooled.
std::optional<GroundPlane> common_ground(const std::vector<ObjectCells>& cells,
                                         const ObjectExtentOptions& options) {
  size_t total = 0;
  for (const ObjectCells& c : cells) total += c.pts.below_box.size();
  // At most about 3000 points (an even subsample): RANSAC's cost stays bounded.
  const size_t step = std::max<size_t>(1, total / 3000);
  std::vector<cv::Point3f> pts;
  std::vector<float> tol;
  for (const ObjectCells& c : cells)
    for (size_t i = 0; i < c.pts.below_box.size(); i += step) {
      pts.push_back(c.pts.below_box[i]);
      tol.push_back(c.below_tol[i]);
    }
  return fit_ground(pts, tol, options.max_ground_tilt_deg);
}

}  // namespace

ObjectExtent measure_object_extent(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                   const cv::Rect2d& box, double disparity_px,
                                   const DistanceModel& model, const cv::Point2d& principal_px,
                                   const std::vector<cv::Rect2d>& nearer,
                                   const ObjectExtentOptions& options) {
  std::vector<ObjectCells> cells;
  cells.push_back(
      object_cells(left_gray, right_gray, box, disparity_px, model, principal_px, nearer, options));
  return extent_of(cells[0], common_ground(cells, options), options);
}

std::vector<std::optional<ObjectExtent>> measure_object_extents(
    const cv::Mat& left_gray, const cv::Mat& right_gray, const std::vector<cv::Rect2d>& boxes,
    const std::vector<StereoMatch>& matches, const DistanceModel& model,
    const cv::Point2d& principal_px, const ObjectExtentOptions& options) {
  std::vector<double> disparities;
  for (size_t i = 0; i < boxes.size(); ++i)
    disparities.push_back(i < matches.size() && matches[i].matched ? matches[i].disparity_px
                                                                   : std::nan(""));
  const BoxDepthOrder order = order_boxes_by_depth(boxes, disparities);
  std::vector<ObjectCells> cells;
  std::vector<size_t> measured;
  for (size_t i = 0; i < boxes.size() && i < matches.size(); ++i) {
    if (!matches[i].matched) continue;
    std::vector<cv::Rect2d> nearer;
    for (size_t j : order.in_front_of[i]) nearer.push_back(boxes[j]);
    cells.push_back(object_cells(left_gray, right_gray, boxes[i], matches[i].disparity_px, model,
                                 principal_px, nearer, options));
    measured.push_back(i);
  }
  const std::optional<GroundPlane> ground = common_ground(cells, options);
  std::vector<std::optional<ObjectExtent>> out(boxes.size());
  for (size_t k = 0; k < cells.size(); ++k) out[measured[k]] = extent_of(cells[k], ground, options);
  return out;
}

}  // namespace camruler::stereo
