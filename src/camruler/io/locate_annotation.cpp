#include "camruler/io/locate_annotation.h"

#include "camruler/media/image_encoding.h"
#include "camruler/plane/cuboid_fit.h"

#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>
#include <cstdio>

namespace camruler::io {
namespace {

// Local projection (io uses plane's types, not its functions; see plane_calibration_io.cpp).
bool project(const plane::PlaneCalibration& cal, const cv::Point3d& p, cv::Point2d& out) {
  if (!cal.pose) {
    if (p.z != 0) return false;
    const cv::Vec3d v = cal.plane_from_image.inv() * cv::Vec3d(p.x, p.y, 1);
    out = {v[0] / v[2], v[1] / v[2]};
    return true;
  }
  const plane::CameraPose& pose = *cal.pose;
  const cv::Vec3d c = pose.cam_from_plane.rotation * cv::Vec3d(p.x, p.y, p.z * cal.up_sign) +
                      pose.cam_from_plane.translation;
  if (c[2] <= 1e-6) return false;
  const cv::Vec3d q = pose.intrinsics.camera_matrix * c;
  out = {q[0] / q[2], q[1] / q[2]};
  return true;
}

cv::Point px(const cv::Point2d& p) {
  return {int(std::lround(p.x)), int(std::lround(p.y))};
}

}  // namespace

cv::Mat annotate_locate(const cv::Mat& bgr, const plane::PlaneCalibration& cal,
                        const plane::LocateReport& report) {
  cv::Mat out = bgr.clone();
  const int thick = std::max(1, int(std::lround(std::max(out.cols, out.rows) / 800.0)));
  // Plane axes: x red, y green, 50 mm long, from the origin.
  cv::Point2d o, ax, ay;
  if (project(cal, {0, 0, 0}, o) && project(cal, {50, 0, 0}, ax) && project(cal, {0, 50, 0}, ay)) {
    cv::arrowedLine(out, px(o), px(ax), {0, 0, 255}, 2 * thick, cv::LINE_AA, 0, 0.15);
    cv::arrowedLine(out, px(o), px(ay), {0, 200, 0}, 2 * thick, cv::LINE_AA, 0, 0.15);
    cv::putText(out, "x", px(ax), cv::FONT_HERSHEY_SIMPLEX, 0.6 * thick, {0, 0, 255}, thick);
    cv::putText(out, "y", px(ay), cv::FONT_HERSHEY_SIMPLEX, 0.6 * thick, {0, 200, 0}, thick);
  }
  for (const plane::LocatedObject& ob : report.objects) {
    cv::polylines(out, std::vector<std::vector<cv::Point>>{ob.silhouette}, true, {255, 255, 255},
                  thick, cv::LINE_AA);
    if (!ob.top_face.empty()) {
      cv::Mat layer = out.clone();
      cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{ob.top_face}, {0, 255, 255});
      cv::addWeighted(layer, 0.25, out, 0.75, 0, out);
    }
    for (const cv::Point2d& p : ob.upper_edge)
      cv::circle(out, px(p), thick, {0, 255, 255}, cv::FILLED);
    for (const cv::Point2d& p : ob.lower_edge)
      cv::circle(out, px(p), thick, {255, 0, 255}, cv::FILLED);
    if (ob.shift_start_in_image && ob.shift_end_in_image)
      cv::arrowedLine(out, px(*ob.shift_start_in_image), px(*ob.shift_end_in_image), {255, 128, 0},
                      2 * thick, cv::LINE_AA, 0, 0.2);
    if (ob.cuboid) {
      const auto corners = plane::cuboid_corners(*ob.cuboid);
      std::array<cv::Point2d, 8> p;
      bool ok = true;
      for (size_t k = 0; k < 8; ++k) ok = ok && project(cal, corners[k], p[k]);
      if (ok) {
        for (int k = 0; k < 4; ++k) {
          cv::line(out, px(p[size_t(k)]), px(p[size_t((k + 1) % 4)]), {255, 80, 0}, thick,
                   cv::LINE_AA);
          cv::line(out, px(p[size_t(k + 4)]), px(p[size_t((k + 1) % 4 + 4)]), {255, 80, 0}, thick,
                   cv::LINE_AA);
          cv::line(out, px(p[size_t(k)]), px(p[size_t(k + 4)]), {255, 80, 0}, thick, cv::LINE_AA);
        }
      }
      cv::Point2d c;
      if (project(cal, {ob.cuboid->center_in_plane.x, ob.cuboid->center_in_plane.y, 0}, c))
        cv::drawMarker(out, px(c), {255, 0, 0}, cv::MARKER_CROSS, 18 * thick, 2 * thick);
    }
    cv::drawMarker(out, px(ob.naive_center_in_image), {0, 0, 255}, cv::MARKER_TILTED_CROSS,
                   14 * thick, 2 * thick);
    if (ob.corrected_center_mm) {
      cv::Point2d c;
      if (project(cal, {ob.corrected_center_mm->x, ob.corrected_center_mm->y, 0}, c))
        cv::drawMarker(out, px(c), {0, 200, 0}, cv::MARKER_DIAMOND, 12 * thick, 2 * thick);
    }
    char label[128];
    const cv::Point2d best = ob.cuboid ? ob.cuboid->center_in_plane
                                       : ob.corrected_center_mm.value_or(ob.naive_center_mm);
    std::snprintf(label, sizeof label, "#%d (%.1f, %.1f) mm%s", ob.id, best.x, best.y,
                  ob.reliable ? "" : " ?");
    cv::putText(out, label, ob.box_in_image.tl() + cv::Point(0, -6 * thick),
                cv::FONT_HERSHEY_SIMPLEX, 0.55 * thick, {0, 0, 0}, 3 * thick, cv::LINE_AA);
    cv::putText(out, label, ob.box_in_image.tl() + cv::Point(0, -6 * thick),
                cv::FONT_HERSHEY_SIMPLEX, 0.55 * thick, {255, 255, 255}, thick, cv::LINE_AA);
  }
  return out;
}

bool write_locate_dump(const std::string& dir, const std::string& name, const cv::Mat& scene_bgr,
                       const cv::Mat& empty_bgr, const plane::PlaneCalibration& calibration,
                       const plane::LocateReport& report) {
  bool ok = media::write_image(dir + "/scene_" + name + ".png", scene_bgr);
  ok = media::write_image(dir + "/empty_" + name + ".png", empty_bgr) && ok;
  const cv::Mat annotated = annotate_locate(scene_bgr, calibration, report);
  ok = media::write_image(dir + "/annotated_" + name + ".png", annotated) && ok;
  const cv::Rect whole(0, 0, scene_bgr.cols, scene_bgr.rows);
  for (const auto& ob : report.objects)
    ok = media::write_image(
             dir + "/object_" + name + "_" + std::to_string(ob.id) + ".png",
             annotated((ob.box_in_image + cv::Size(40, 40) - cv::Point(20, 20)) & whole)) &&
         ok;
  return ok;
}

}  // namespace camruler::io
