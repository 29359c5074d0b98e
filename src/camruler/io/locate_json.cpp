#include "camruler/io/locate_json.h"

#include <cmath>

namespace camruler::io {
namespace {

double round_to(double v, double step) {
  return std::round(v / step) * step;
}

nlohmann::json point_mm(const cv::Point2d& p) {
  return {round_to(p.x, 0.001), round_to(p.y, 0.001)};
}
nlohmann::json point_px(const cv::Point2d& p) {
  return {round_to(p.x, 0.01), round_to(p.y, 0.01)};
}

template <typename P>
nlohmann::json polyline(const std::vector<P>& pts) {
  nlohmann::json out = nlohmann::json::array();
  for (const P& p : pts) out.push_back({p.x, p.y});
  return out;
}

const char* corner_name(plane::OriginCorner c) {
  static const char* names[] = {"tl", "tr", "br", "bl"};
  return names[int(c)];
}

}  // namespace

nlohmann::json plane_calibration_to_json(const plane::PlaneCalibration& c) {
  nlohmann::json j;
  j["image_size"] = {c.image_size.width, c.image_size.height};
  j["board"] = {{"inner_cols", c.board.inner_cols},
                {"inner_rows", c.board.inner_rows},
                {"square_mm", c.board.square_mm}};
  j["origin"] = corner_name(c.origin);
  j["x_clockwise"] = c.x_clockwise;
  j["finder"] = c.finder;
  j["board_size_mm"] = {c.board_size_mm.width, c.board_size_mm.height};
  j["mm_per_px"] = c.mm_per_px;
  j["origin_in_image"] = point_px(c.origin_in_image);
  j["rms_mm"] = c.rms_mm;
  nlohmann::json h = nlohmann::json::array();
  for (int r = 0; r < 3; ++r)
    h.push_back({c.plane_from_image(r, 0), c.plane_from_image(r, 1), c.plane_from_image(r, 2)});
  j["plane_from_image"] = h;
  if (c.pose) {
    const cv::Vec3d center =
        -(c.pose->cam_from_plane.rotation.t() * c.pose->cam_from_plane.translation);
    j["camera"] = {{"from_given_intrinsics", c.pose->from_given_intrinsics},
                   {"focal_px", c.pose->intrinsics.camera_matrix(0, 0)},
                   {"tilt_deg", c.pose->tilt_deg},
                   {"center_in_plane_mm", {center[0], center[1], center[2] * c.up_sign}}};
  } else {
    j["camera"] = nullptr;
  }
  // Only when the empty cell's photo is kept, so that other calibrations' JSON is unchanged.
  if (c.background)
    j["background"] = {
        {"image", c.background->path},
        {"image_size", {c.background->image_size.width, c.background->image_size.height}},
        {"hash", c.background->content_hash}};
  return j;
}

nlohmann::json locate_report_to_json(const plane::LocateReport& report,
                                     const plane::PlaneCalibration& calibration,
                                     const std::string& image_name) {
  nlohmann::json j;
  j["schema"] = kLocateSchema;
  j["version"] = CAMRULER_VERSION;
  j["image"] = image_name;
  j["ok"] = report.ok();
  if (!report.ok()) j["reason"] = report.reason;
  j["units"] = "mm";
  j["object_finder"] = report.object_finder;
  if (!report.note.empty()) j["note"] = report.note;
  j["pose_known"] = report.pose_known;
  j["pose_from_given_intrinsics"] = report.pose_from_given_intrinsics;
  j["calibration"] = plane_calibration_to_json(calibration);
  j["timings_ms"] = {{"find", report.timings.find_ms},
                     {"segment", report.timings.segment_ms},
                     {"correct", report.timings.correct_ms},
                     {"cuboid", report.timings.cuboid_ms},
                     {"total", report.timings.total_ms}};
  nlohmann::json objects = nlohmann::json::array();
  for (const plane::LocatedObject& o : report.objects) {
    nlohmann::json jo;
    jo["id"] = o.id;
    jo["class"] = o.class_name;
    jo["score"] = o.score;
    jo["box_px"] = {o.box_in_image.x, o.box_in_image.y, o.box_in_image.width,
                    o.box_in_image.height};
    jo["naive_center_mm"] = point_mm(o.naive_center_mm);
    jo["naive_center_px"] = point_px(o.naive_center_in_image);
    jo["box_center_mm"] = point_mm(o.box_center_mm);
    // M-Calib's corrected centre: with the pose, the top face brought down from the height
    // fitted to the edges ("pose-height"); without it, the paper's uniform shift.
    jo["corrected_center_mm"] =
        o.corrected_center_mm ? point_mm(*o.corrected_center_mm) : nlohmann::json();
    jo["corrected_method"] =
        o.corrected_center_mm ? nlohmann::json(o.corrected_method) : nlohmann::json();
    jo["uniform_shift_center_mm"] =
        o.uniform_shift_center_mm ? point_mm(*o.uniform_shift_center_mm) : nlohmann::json();
    jo["corrected_pose_center_mm"] =
        o.corrected_pose_center_mm ? point_mm(*o.corrected_pose_center_mm) : nlohmann::json();
    jo["height_from_shift_mm"] =
        o.height_from_shift_mm ? nlohmann::json(*o.height_from_shift_mm) : nlohmann::json();
    jo["height_from_edges_mm"] =
        o.height_from_edges_mm ? nlohmann::json(*o.height_from_edges_mm) : nlohmann::json();
    if (o.shift_start_in_image && o.shift_end_in_image)
      jo["v_ul_px"] = {{"start", point_px(*o.shift_start_in_image)},
                       {"end", point_px(*o.shift_end_in_image)}};
    else
      jo["v_ul_px"] = nullptr;
    if (o.cuboid) {
      jo["cuboid"] = {{"center_mm", point_mm(o.cuboid->center_in_plane)},
                      {"yaw_deg", o.cuboid->yaw_rad * 180.0 / CV_PI},
                      {"length_mm", o.cuboid->length_mm},
                      {"width_mm", o.cuboid->width_mm},
                      {"height_mm", o.cuboid->height_mm},
                      {"rms_px", o.cuboid_rms_px}};
    } else {
      jo["cuboid"] = nullptr;
    }
    // The best centre available: cuboid, then corrected (pose-height, else uniform), then naive.
    const cv::Point2d best =
        o.cuboid ? o.cuboid->center_in_plane : o.corrected_center_mm.value_or(o.naive_center_mm);
    jo["center_mm"] = point_mm(best);
    jo["reliable"] = o.reliable;
    jo["warnings"] = o.warnings;
    jo["silhouette_px"] = polyline(o.silhouette);
    jo["top_face_px"] = polyline(o.top_face);
    objects.push_back(std::move(jo));
  }
  j["objects"] = std::move(objects);
  return j;
}

}  // namespace camruler::io
