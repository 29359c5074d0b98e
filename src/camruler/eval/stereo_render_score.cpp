#include "camruler/eval/stereo_render_score.h"

#include "camruler/eval/stereo_statistics.h"

#include <cmath>

namespace camruler::eval {

namespace {

// The fitted box beside the row: W x H x D (mm), yaw, points, g when its bottom is the ground.
std::string extent_columns(const RenderObjectScore& r) {
  if (!r.extent) return "";
  if (!r.extent->box) return "  3D: " + r.extent->reason;
  const stereo::FittedBox3d& b = *r.extent->box;
  return formatted("  3D %.0fx%.0fx%.0f%s yaw %.0f pts %d%s Zp %.0f (true %.0fx%.0fx%.0f)",
                   b.width_mm, b.height_mm, b.depth_mm, b.depth_observed ? "" : "?", b.yaw_deg,
                   b.points, b.height_from_ground ? " g" : "", *r.extent->surface_distance_mm,
                   r.truth.box_truth.length_mm, r.truth.box_truth.width_mm,
                   r.truth.box_truth.height_mm);
}

std::string row_text(const RenderObjectScore& r) {
  const RenderObjectTruth& t = r.truth;
  std::string text = formatted("%-6s %-3d %-7s %-18s %7.0f %5.0f %5.0f %s ", r.scene.c_str(), t.id,
                               t.label.c_str(), t.shape.c_str(), t.z_mm, t.width_mm, t.height_mm,
                               t.size_scored ? "*" : " ");
  if (!r.estimate) return text + "no result: " + r.reason + "\n";
  const stereo::SizeEstimate& e = *r.estimate;
  text += formatted("%7.0f %5.0f %5.0f %8.2f %3d %5.1f %5.1f %5.1f", e.distance_mm, e.width_mm,
                    e.height_mm, r.match.disparity_px, r.match.patches_used,
                    stereo::accuracy_percent(e.distance_mm, t.z_mm),
                    stereo::accuracy_percent(e.width_mm, t.width_mm),
                    stereo::accuracy_percent(e.height_mm, t.height_mm));
  return text + (r.match.matched_by == "patches" ? "" : "  by " + r.match.matched_by) +
         extent_columns(r) + "\n";
}

bool is_cylinder(const std::string& shape) {
  return shape.rfind("cylinder", 0) == 0;
}

// The 3D extent's figures: distance from the object's points, and the fitted box's sides
// against the whole object's dimensions, for every object (any yaw) and for the face-on ones
// scored above by box x Z / f. A cylinder's depth (half of it shows) is not scored.
std::string render_extent_text(const std::vector<RenderObjectScore>& rows) {
  std::vector<double> by_points, by_match;
  std::vector<Box3dAccuracy> all, face_on;
  int without = 0, matched = 0;
  for (const RenderObjectScore& r : rows) {
    if (!r.estimate) continue;
    ++matched;
    if (!r.extent || !r.extent->box) {
      ++without;
      continue;
    }
    if (!(r.truth.box_truth.height_mm > 0)) continue;  // the truth has no dimensions
    by_points.push_back(stereo::accuracy_percent(*r.extent->surface_distance_mm, r.truth.z_mm));
    by_match.push_back(stereo::accuracy_percent(r.estimate->distance_mm, r.truth.z_mm));
    Box3dAccuracy a = score_box3d(*r.extent->box, r.truth.box_truth);
    if (is_cylinder(r.truth.shape)) {  // both horizontal sides are the diameter; depth unseen
      a.width = stereo::accuracy_percent(r.extent->box->width_mm, r.truth.box_truth.width_mm);
      a.length.reset();
    }
    all.push_back(a);
    if (r.truth.size_scored) face_on.push_back(a);
  }
  if (matched == 0) return "";
  std::string text = formatted(
      "3D box       %zu of %d matched objects (%d without); distance from the points' median "
      "depth %s%%, the match's %s%% on the same objects\n",
      all.size(), matched, without, fixed_decimals(mean_of(by_points), 2).c_str(),
      fixed_decimals(mean_of(by_match), 2).c_str());
  text += box3d_summary_line("  all", all);
  text += box3d_summary_line("  face-on", face_on);
  return text;
}

}  // namespace

bool render_size_scored(const std::string& shape, double front_face_cos_angle) {
  const bool cylinder = shape.rfind("cylinder", 0) == 0;
  return cylinder || front_face_cos_angle >= std::cos(kFaceOnDegrees * CV_PI / 180);
}

std::vector<RenderObjectScore> score_render_scene(
    const std::string& scene, const std::vector<RenderObjectTruth>& objects,
    const std::vector<stereo::StereoMatch>& matches, const stereo::DistanceModel& model,
    const std::vector<std::optional<stereo::ObjectExtent>>& extents) {
  std::vector<RenderObjectScore> rows;
  for (size_t i = 0; i < objects.size() && i < matches.size(); ++i) {
    RenderObjectScore row{scene,        objects[i],        matches[i],
                          std::nullopt, matches[i].reason, std::nullopt};
    if (row.match.matched) {
      row.estimate =
          model.estimate(row.match.disparity_px, row.truth.box.width, row.truth.box.height);
      if (!row.estimate) row.reason = "the model has no distance for this disparity";
      if (i < extents.size()) row.extent = extents[i];
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string render_per_object_text(const std::vector<RenderObjectScore>& rows) {
  // *: width and height scored (cylinder or face-on box).
  std::string text =
      "scene  id  label   shape              truth_Z  true_w true_h   "
      "est_Z est_w est_h disparity patches dist% width% height%\n";
  for (const RenderObjectScore& r : rows) text += row_text(r);
  return text;
}

std::string render_summary_text(const std::vector<RenderObjectScore>& rows) {
  std::vector<double> distance, width, height;
  int without = 0, sized = 0;
  for (const RenderObjectScore& r : rows) {
    sized += r.truth.size_scored;
    if (!r.estimate) {
      ++without;
      continue;
    }
    distance.push_back(stereo::accuracy_percent(r.estimate->distance_mm, r.truth.z_mm));
    if (!r.truth.size_scored) continue;
    width.push_back(stereo::accuracy_percent(r.estimate->width_mm, r.truth.width_mm));
    height.push_back(stereo::accuracy_percent(r.estimate->height_mm, r.truth.height_mm));
  }
  const std::string n = std::to_string(rows.size());
  return render_extent_text(rows) + "distance     " + std::to_string(distance.size()) +
         " objects  " + fixed_decimals(mean_of(distance), 2) +
         "%   (against the front face's depth along the left camera's axis)\n" + "width        " +
         std::to_string(width.size()) + " objects  " + fixed_decimals(mean_of(width), 2) +
         "%   (box x Z / f; cylinders and boxes within " + formatted("%g", kFaceOnDegrees) +
         " degrees of face-on: " + std::to_string(sized) + " of " + n + ")\n" + "height       " +
         std::to_string(height.size()) + " objects  " + fixed_decimals(mean_of(height), 2) + "%\n" +
         "no result    " + std::to_string(without) + " of " + n + "\n";
}

}  // namespace camruler::eval
