// Ground truth of a SceneSpec: what a perfect measurement would report.
#include "camruler/synth/scene.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace camruler::synth {
namespace {

bool inside_sheet(const SheetPlacement& sheet, const cv::Point2d& point_in_world) {
  const cv::Point2d p = sheet.sheet_from_world(point_in_world);
  if (sheet.spec.is_disc()) return cv::norm(p) <= sheet.spec.short_mm / 2.0;
  return p.x >= 0 && p.y >= 0 && p.x <= sheet.spec.short_mm && p.y <= sheet.spec.long_mm;
}

struct Projected {
  cv::Rect2d bbox;
  bool inside = true;
  std::vector<cv::Point2d> hull;  // convex hull of the points in front of the camera
};

Projected project_points(const PinholeCamera& cam, const std::vector<cv::Point3d>& points) {
  Projected out;
  std::vector<cv::Point2f> in_front;
  double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const auto& p : points) {
    const auto q = cam.project(p);
    if (!q) {
      out.inside = false;
      continue;
    }
    in_front.emplace_back(float(q->x), float(q->y));
    x0 = std::min(x0, q->x);
    y0 = std::min(y0, q->y);
    x1 = std::max(x1, q->x);
    y1 = std::max(y1, q->y);
    if (q->x < 0 || q->y < 0 || q->x > cam.width || q->y > cam.height) out.inside = false;
  }
  if (x1 >= x0) out.bbox = cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
  if (in_front.size() >= 3) {
    std::vector<cv::Point2f> hull;
    cv::convexHull(in_front, hull);
    out.hull.assign(hull.begin(), hull.end());
  }
  return out;
}

// `outline_points`: the 3D points whose projections bound the object in the image (empty: the
// footprint at z = 0 and at top_z).
ObjectTruth footprint_truth(const SceneSpec& spec, const std::string& kind,
                            const std::vector<cv::Point2d>& footprint_in_world, double top_z,
                            double height_mm, const std::vector<cv::Point3d>& outline_points = {}) {
  ObjectTruth t;
  t.kind = kind;
  t.height_mm = height_mm;
  const SheetPlacement* sheet = spec.sheets.empty() ? nullptr : &spec.sheets.front();
  std::vector<cv::Point2d> in_sheet;
  in_sheet.reserve(footprint_in_world.size());
  int n_in = 0;
  for (const auto& p : footprint_in_world) {
    in_sheet.push_back(sheet ? sheet->sheet_from_world(p) : p);
    if (sheet && inside_sheet(*sheet, p)) ++n_in;
  }
  t.metrics = compute_shape_metrics(in_sheet);
  t.center_in_sheet = t.metrics.centroid_mm;
  const cv::Point2d c_world =
      sheet ? sheet->world_from_sheet(t.center_in_sheet) : t.center_in_sheet;
  if (auto q = spec.camera.project({c_world.x, c_world.y, 0.0})) t.center_in_image = *q;
  t.overhangs_sheet = n_in > 0 && n_in < int(footprint_in_world.size());
  std::vector<cv::Point3d> pts = outline_points;
  if (pts.empty())
    for (const auto& p : footprint_in_world) {
      pts.emplace_back(p.x, p.y, top_z);
      if (height_mm > 0) pts.emplace_back(p.x, p.y, 0.0);
    }
  const Projected pr = project_points(spec.camera, pts);
  t.fully_visible = pr.inside;
  t.bbox_in_image = pr.bbox;
  t.silhouette_in_image = pr.hull;
  return t;
}

constexpr int kCylinderOutlinePoints = 180;

// Points on the two end circles of a cylinder: their projections' hull is its silhouette.
std::vector<cv::Point3d> cylinder_outline_points(const CylinderObject& c) {
  const double r = c.diameter_mm / 2;
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < kCylinderOutlinePoints; ++i) {
    const double t = 2 * CV_PI * i / kCylinderOutlinePoints;
    if (c.lying) {
      const cv::Point2d axis(std::cos(c.yaw_rad), std::sin(c.yaw_rad)), side(-axis.y, axis.x);
      for (double end : {-c.length_mm / 2, c.length_mm / 2}) {
        const cv::Point2d q = c.center_in_world + axis * end + side * (r * std::cos(t));
        pts.emplace_back(q.x, q.y, r + r * std::sin(t));
      }
    } else {
      for (double z : {0.0, c.length_mm})
        pts.emplace_back(c.center_in_world.x + r * std::cos(t),
                         c.center_in_world.y + r * std::sin(t), z);
    }
  }
  return pts;
}

}  // namespace

BoxObject cylinder_bounding_box(const CylinderObject& c) {
  BoxObject b;
  b.kind = c.kind();
  b.center_in_world = c.center_in_world;
  b.yaw_rad = c.lying ? c.yaw_rad : 0;
  b.length_mm = c.lying ? c.length_mm : c.diameter_mm;
  b.width_mm = c.diameter_mm;
  b.height_mm = c.height_mm();
  b.bgr = c.bgr;
  return b;
}

std::vector<cv::Point2d> cylinder_footprint_in_world(const CylinderObject& c) {
  if (c.lying) return box_footprint_in_world(cylinder_bounding_box(c));
  std::vector<cv::Point2d> out;
  for (int i = 0; i < kCylinderOutlinePoints; ++i) {
    const double t = 2 * CV_PI * i / kCylinderOutlinePoints;
    out.emplace_back(c.center_in_world.x + c.diameter_mm / 2 * std::cos(t),
                     c.center_in_world.y + c.diameter_mm / 2 * std::sin(t));
  }
  return out;
}

std::vector<cv::Point2d> box_footprint_in_world(const BoxObject& box) {
  const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
  const double hl = box.length_mm / 2, hw = box.width_mm / 2;
  const cv::Point2d local[4] = {{-hl, -hw}, {hl, -hw}, {hl, hw}, {-hl, hw}};
  std::vector<cv::Point2d> out;
  for (const auto& p : local)
    out.emplace_back(box.center_in_world.x + c * p.x - s * p.y,
                     box.center_in_world.y + s * p.x + c * p.y);
  return out;
}

SceneTruth compute_truth(const SceneSpec& spec) {
  SceneTruth truth;
  const PinholeCamera& cam = spec.camera;
  for (const SheetPlacement& sheet : spec.sheets) {
    std::array<cv::Point2d, 4> corners;
    // A disc has no corners: its four rim points on the sheet frame's +x, +y, -x, -y axes stand in.
    const double r = sheet.spec.short_mm / 2.0;
    std::array<cv::Point2d, 4> pts;
    if (sheet.spec.is_disc())
      pts = {cv::Point2d(r, 0), cv::Point2d(0, r), cv::Point2d(-r, 0), cv::Point2d(0, -r)};
    else
      pts = {cv::Point2d(0, 0), cv::Point2d(sheet.spec.short_mm, 0),
             cv::Point2d(sheet.spec.short_mm, sheet.spec.long_mm),
             cv::Point2d(0, sheet.spec.long_mm)};
    for (int i = 0; i < 4; ++i) {
      const cv::Point2d w = sheet.world_from_sheet(pts[i]);
      const auto q = cam.project({w.x, w.y, 0.0});
      corners[i] = q ? *q : cv::Point2d(-1, -1);
    }
    truth.sheet_corners_in_image.push_back(corners);
  }
  for (const FlatObject& obj : spec.flat_objects)
    truth.objects.push_back(
        footprint_truth(spec, obj.kind, obj.outline_in_world, obj.thickness_mm, 0.0));
  for (const BoxObject& box : spec.boxes)
    truth.objects.push_back(
        footprint_truth(spec, box.kind, box_footprint_in_world(box), box.height_mm, box.height_mm));
  for (const CylinderObject& c : spec.cylinders)
    truth.objects.push_back(footprint_truth(spec, c.kind(), cylinder_footprint_in_world(c),
                                            c.height_mm(), c.height_mm(),
                                            cylinder_outline_points(c)));
  truth.tilt_deg = camera_tilt_deg(cam);
  truth.lighting = lighting_name(spec.lighting);
  if (spec.light_tint != cv::Vec3d(1, 1, 1)) truth.lighting += "+coloured";
  if (spec.glare_level > 0) truth.lighting += "+glare";
  truth.table = table_surface_name(resolved_table_surface(spec));
  truth.intrinsics = cam.intrinsics();
  truth.image_size = cv::Size(cam.width, cam.height);
  truth.distortion = cam.distortion;
  truth.cam_from_world.rotation = cam.cam_from_world.rotation;
  truth.cam_from_world.translation = cam.cam_from_world.translation;
  return truth;
}

}  // namespace camruler::synth
