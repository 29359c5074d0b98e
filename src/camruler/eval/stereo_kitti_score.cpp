#include "camruler/eval/stereo_kitti_score.h"

#include "camruler/eval/stereo_statistics.h"
#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/kitti_difficulty.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace camruler::eval {

namespace {

const char* level_limits(stereo::KittiDifficulty level) {
  switch (level) {
    case stereo::KittiDifficulty::kEasy:
      return "height >= 40 px, occluded 0, truncated <= 0.15";
    case stereo::KittiDifficulty::kModerate:
      return "height >= 25 px, occluded <= 1, truncated <= 0.30";
    case stereo::KittiDifficulty::kHard:
      return "height >= 25 px, occluded <= 2, truncated <= 0.50";
  }
  return "";
}

double accuracy(const KittiObjectScore& r) {
  return stereo::accuracy_percent(r.estimate_m, r.truth_m);
}

// The fitted box beside the row: W x H x D (m), yaw, points, g when its bottom is the ground,
// the points' median depth, and the label's w x h x l.
std::string extent_columns(const KittiObjectScore& r) {
  if (!r.extent) return "";
  if (!r.extent->box) return "  3D: " + r.extent->reason;
  const stereo::FittedBox3d& b = *r.extent->box;
  const Box3dAccuracy a = score_box3d(b, r.box_truth);
  return formatted(
      "  3D %.2fx%.2fx%.2f%s yaw %.0f pts %d%s Zp %.2f (label %.2fx%.2fx%.2f; w %.0f%% h "
      "%.0f%% l %.0f%%)",
      b.width_mm / 1000, b.height_mm / 1000, b.depth_mm / 1000, b.depth_observed ? "" : "?",
      b.yaw_deg, b.points, b.height_from_ground ? " g" : "", *r.extent->surface_distance_mm / 1000,
      r.box_truth.width_mm / 1000, r.box_truth.height_mm / 1000, r.box_truth.length_mm / 1000,
      a.width, a.height, a.length.value_or(NAN));
}

// The figures of the 3D extent from the disparity inside each box: the distance from the
// object's points beside the match's, and the fitted boxes' sides against the labels.
std::string kitti_extent_text(const std::vector<KittiObjectScore>& rows) {
  std::vector<double> by_points, by_match, height_2d;
  std::map<std::string, std::vector<Box3dAccuracy>> boxes;
  int without_box = 0, matched = 0;
  for (const KittiObjectScore& r : rows) {
    if (!r.matched) continue;
    ++matched;
    if (!r.extent || !r.extent->box) {
      ++without_box;
      continue;
    }
    by_points.push_back(stereo::accuracy_percent(*r.extent->surface_distance_mm / 1000, r.truth_m));
    by_match.push_back(accuracy(r));
    boxes[r.type].push_back(score_box3d(*r.extent->box, r.box_truth));
    if (r.type == "Car")
      height_2d.push_back(
          stereo::accuracy_percent(r.box_times_z_height_m * 1000, r.box_truth.height_mm));
  }
  if (matched == 0 || by_points.empty()) return "";
  std::string text = "\n3D extent from the disparity inside the box (" +
                     std::to_string(by_points.size()) + " of " + std::to_string(matched) +
                     " matched objects with a fitted box, " + std::to_string(without_box) +
                     " without)\n";
  text += "distance     points' median depth " + fixed_decimals(mean_of(by_points), 2) +
          "%, the match's " + fixed_decimals(mean_of(by_match), 2) + "% on the same objects\n";
  for (const auto& [type, v] : boxes) text += box3d_summary_line(type, v);
  text += "Car height from box x Z / f: " + fixed_decimals(mean_of(height_2d), 2) + "%\n";
  return text;
}

}  // namespace

std::vector<KittiObjectScore> score_kitti_frame(
    const KittiFrameTruth& truth, const std::vector<stereo::StereoMatch>& matches,
    int* without_truth, const std::vector<std::optional<stereo::ObjectExtent>>& extents) {
  std::vector<stereo::UprightBox> boxes;
  for (const KittiObjectTruth& o : truth.objects) boxes.push_back(o.box_in_camera);
  const double f = truth.focal_px();
  const stereo::DistanceModel model = stereo::DistanceModel::pinhole(f, truth.baseline_m() * 1000);
  std::vector<KittiObjectScore> rows;
  for (size_t i = 0; i < truth.objects.size() && i < matches.size(); ++i) {
    const KittiObjectTruth& o = truth.objects[i];
    KittiObjectScore row;
    row.frame = truth.id;
    row.type = o.type;
    row.occluded = o.occluded;
    row.truncated = o.truncated;
    row.box_height_px = o.box_in_left.height;
    row.center_m = o.box_in_camera.bottom_centre_in_camera[2];
    const stereo::VisibleSurface surface = stereo::visible_surface_depth(
        boxes, i, o.box_in_left, f, truth.p2(1, 1), truth.p2(0, 2), truth.p2(1, 2));
    if (!surface.depth) {  // no ray reaches the labelled box: nothing to score against
      ++*without_truth;
      continue;
    }
    row.truth_m = *surface.depth;
    row.truth_occluded_percent = 100.0 * surface.rays_occluded / std::max(1, surface.rays_hit);
    row.truth_hidden = surface.hidden;
    const stereo::StereoMatch& m = matches[i];
    row.matched = m.matched;
    row.reason = m.reason;
    row.matched_by = m.matched_by;
    row.score = m.score;
    if (m.matched) {
      row.disparity = m.disparity_px;
      if (auto e = model.estimate(m.disparity_px, o.box_in_left.width, o.box_in_left.height)) {
        row.estimate_m = e->distance_mm / 1000;
        row.box_times_z_height_m = e->height_mm / 1000;
      } else {
        row.matched = false;
        row.reason = "the model has no distance for this disparity";
      }
    }
    const stereo::UprightBox& b = o.box_in_camera;
    // KITTI's rotation_y turns the length from the camera's x axis about its y (down) axis.
    row.box_truth = {b.length * 1000, b.width * 1000, b.height * 1000,
                     cv::Vec3d(std::cos(b.yaw), 0, -std::sin(b.yaw))};
    if (row.matched && i < extents.size()) row.extent = extents[i];
    rows.push_back(row);
  }
  return rows;
}

std::string kitti_per_object_text(const std::vector<KittiObjectScore>& rows) {
  // occl%: share of the rays through the 2D box that hit another labelled box first (left out
  // of the truth); an H marks a box the labels say is hidden entirely.
  std::string text =
      "frame   type        occ trunc occl%  truth_m centre_m estimate_m disparity score   acc%\n";
  for (const KittiObjectScore& r : rows) {
    text += formatted("%-7s %-11s %-3d %5.2f %4.0f%s %8.2f %8.2f ", r.frame.c_str(), r.type.c_str(),
                      r.occluded, r.truncated, r.truth_occluded_percent, r.truth_hidden ? "H" : " ",
                      r.truth_m, r.center_m);
    if (r.matched)
      text +=
          formatted("%10.2f %9.2f %5.2f %6.1f", r.estimate_m, r.disparity, r.score, accuracy(r)) +
          (r.matched_by == "patches" ? "" : "  by " + r.matched_by) + extent_columns(r) + "\n";
    else
      text += "unmatched: " + r.reason + "\n";
  }
  return text;
}

std::string kitti_summary_text(const std::vector<KittiObjectScore>& rows) {
  std::map<std::string, std::vector<double>> by_class;
  std::vector<double> all, all_center, visible;
  int unmatched = 0;
  for (const KittiObjectScore& r : rows) {
    if (!r.matched) {
      ++unmatched;
      continue;
    }
    all.push_back(accuracy(r));
    all_center.push_back(stereo::accuracy_percent(r.estimate_m, r.center_m));
    by_class[r.type].push_back(accuracy(r));
    if (r.occluded <= 1 && r.truncated < 0.5) visible.push_back(accuracy(r));
  }
  std::string text = "class        objects  mean distance accuracy (visible surface)\n";
  for (const auto& [type, v] : by_class)
    text += type + std::string(std::max<size_t>(1, 13 - type.size()), ' ') +
            std::to_string(v.size()) + "        " + fixed_decimals(mean_of(v), 2) + "%\n";
  text += "all          " + std::to_string(all.size()) + "       " +
          fixed_decimals(mean_of(all), 2) + "%   (median " + fixed_decimals(median_of(all), 2) +
          "%; against the box centre instead: " + fixed_decimals(mean_of(all_center), 2) + "%)\n";
  text += "visible      " + std::to_string(visible.size()) + "       " +
          fixed_decimals(mean_of(visible), 2) +
          "%   (objects not largely occluded, occluded 0-1, and truncated < 0.5)\n";
  // KITTI's own benchmark levels (cumulative; truncated over 0.5 is in none of them).
  for (stereo::KittiDifficulty level :
       {stereo::KittiDifficulty::kEasy, stereo::KittiDifficulty::kModerate,
        stereo::KittiDifficulty::kHard}) {
    std::vector<double> v;
    int missed = 0;
    for (const KittiObjectScore& r : rows) {
      if (!stereo::in_kitti_difficulty(r.box_height_px, r.occluded, r.truncated, level)) continue;
      if (r.matched)
        v.push_back(accuracy(r));
      else
        ++missed;
    }
    const std::string name = stereo::kitti_difficulty_name(level);
    text += name + std::string(13 - name.size(), ' ') + std::to_string(v.size()) + "       " +
            fixed_decimals(mean_of(v), 2) + "%   (KITTI " + name + ": " + level_limits(level) +
            "; " + std::to_string(missed) + " unmatched)\n";
  }
  text += "unmatched    " + std::to_string(unmatched) + " (reported, not measured)\n";
  return text + kitti_extent_text(rows);
}

}  // namespace camruler::eval
