#include "camruler/eval/stereo_render_score.h"

#include "camruler/eval/stereo_statistics.h"

#include <cmath>

namespace camruler::eval {

namespace {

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
  return text + (r.match.matched_by == "patches" ? "" : "  by " + r.match.matched_by) + "\n";
}

}  // namespace

bool render_size_scored(const std::string& shape, double front_face_cos_angle) {
  const bool cylinder = shape.rfind("cylinder", 0) == 0;
  return cylinder || front_face_cos_angle >= std::cos(kFaceOnDegrees * CV_PI / 180);
}

std::vector<RenderObjectScore> score_render_scene(const std::string& scene,
                                                  const std::vector<RenderObjectTruth>& objects,
                                                  const std::vector<stereo::StereoMatch>& matches,
                                                  const stereo::DistanceModel& model) {
  std::vector<RenderObjectScore> rows;
  for (size_t i = 0; i < objects.size() && i < matches.size(); ++i) {
    RenderObjectScore row{scene, objects[i], matches[i], std::nullopt, matches[i].reason};
    if (row.match.matched) {
      row.estimate =
          model.estimate(row.match.disparity_px, row.truth.box.width, row.truth.box.height);
      if (!row.estimate) row.reason = "the model has no distance for this disparity";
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
  return "distance     " + std::to_string(distance.size()) + " objects  " +
         fixed_decimals(mean_of(distance), 2) +
         "%   (against the front face's depth along the left camera's axis)\n" + "width        " +
         std::to_string(width.size()) + " objects  " + fixed_decimals(mean_of(width), 2) +
         "%   (box x Z / f; cylinders and boxes within " + formatted("%g", kFaceOnDegrees) +
         " degrees of face-on: " + std::to_string(sized) + " of " + n + ")\n" + "height       " +
         std::to_string(height.size()) + " objects  " + fixed_decimals(mean_of(height), 2) + "%\n" +
         "no result    " + std::to_string(without) + " of " + n + "\n";
}

}  // namespace camruler::eval
