#include "camruler/eval/measure_tally_text.h"

#include "camruler/eval/text_format.h"

#include <algorithm>

namespace camruler::eval {
namespace {

std::string ratio(int part, int whole) {
  return formatted("%d/%d", part, whole);
}

std::string group_row(const std::string& group, const std::string& name, const MeasureTally& t) {
  return formatted("  %-8s %-14s %9s %5d | %9s %8.2f | %9s %8.2f | %5d %8d\n", group.c_str(),
                   name.c_str(), ratio(t.sheets_found, t.scenes).c_str(), t.wrong_sheets,
                   ratio(t.flat_matched, t.flat_objects).c_str(), t.flat_mae_mm(),
                   ratio(t.solid_matched, t.solid_objects).c_str(), t.solid_mae_mm(), t.split,
                   t.spurious);
}

}  // namespace

std::string tally_summary_text(const GroupedTally& tally, const std::string& title) {
  const MeasureTally& a = tally.all;
  std::string out = formatted("\n%s: %d scenes\n", title.c_str(), a.scenes);
  out +=
      formatted("  sheet found             %s (%.1f%%)\n", ratio(a.sheets_found, a.scenes).c_str(),
                100.0 * a.sheets_found / std::max(1, a.scenes));
  out += formatted("  confident wrong sheets  %d (a corner more than 1%% of the diagonal off)\n",
                   a.wrong_sheets);
  out += formatted("  flat objects            %s matched, MAE %.2f mm\n",
                   ratio(a.flat_matched, a.flat_objects).c_str(), a.flat_mae_mm());
  out += formatted("  3D objects              %s matched, footprint MAE %.2f mm\n",
                   ratio(a.solid_matched, a.solid_objects).c_str(), a.solid_mae_mm());
  out += formatted("  split objects           %d (matched by more than one report)\n", a.split);
  out += formatted("  spurious reports        %d (matching no object)\n", a.spurious);
  out += formatted("\n  %-8s %-14s %9s %5s | %9s %8s | %9s %8s | %5s %8s\n", "group", "", "sheet",
                   "wrong", "flat", "MAE mm", "3D", "MAE mm", "split", "spurious");
  for (const auto& [name, t] : tally.by_texture) out += group_row("texture", name, t);
  for (const auto& [name, t] : tally.by_lighting) out += group_row("lighting", name, t);
  for (const auto& [name, t] : tally.by_light_extra) out += group_row("light", name, t);
  for (const auto& [name, t] : tally.by_tilt) out += group_row("tilt", name + " deg", t);
  if (!tally.solid_by_shape.empty())
    out += formatted("\n  %-20s %9s %7s %8s %8s %8s %8s\n", "3D objects by shape", "matched",
                     "shape", "L MAE", "W MAE", "H MAE", "heights");
  for (const auto& [name, t] : tally.solid_by_shape)
    out += formatted("  %-20s %9s %7s %8.2f %8.2f %8.2f %8s\n", name.c_str(),
                     ratio(t.matched, t.objects).c_str(), ratio(t.shape_right, t.matched).c_str(),
                     t.length_mae_mm(), t.width_mae_mm(), t.height_mae_mm(),
                     ratio(t.heights, t.matched).c_str());
  return out;
}

std::string scene_score_text(const TrueScene& truth, const ReportedScene& reported,
                             const SceneScore& score) {
  std::string out = formatted("  %s %s %s tilt=%.0f ", truth.name.c_str(), truth.texture.c_str(),
                              truth.lighting.c_str(), truth.tilt_deg);
  if (!score.sheet_found)
    out += "not found: " + reported.message.substr(0, 90);
  else if (score.corner_error)
    out += formatted("conf=%.2f corner error %.4f of the diagonal%s", reported.confidence,
                     *score.corner_error, score.wrong_sheet ? " WRONG" : "");
  out += "\n     ";
  for (size_t i = 0; i < truth.objects.size(); ++i) {
    const TrueObject& t = truth.objects[i];
    const ObjectScore& s = score.objects[i];
    out += formatted("%s%s %s%.0fx%.0f", i ? "; " : "", t.shape.c_str(), s.flat ? "" : "3D ",
                     std::max(t.length_mm, t.width_mm), std::min(t.length_mm, t.width_mm));
    if (!s.scored)
      out += " not scored";
    else if (s.reports == 0)
      out += " MISSING";
    else
      out += formatted("->%.1fx%.1f(%d)", s.length_mm, s.width_mm, s.reports);
    if (!s.flat && s.reports > 0) {
      out += " H" + (s.height_error_mm ? formatted("%.0f err %.1f", t.height_mm, *s.height_error_mm)
                                       : formatted("%.0f -", t.height_mm));
      if (!s.reported_shape.empty()) out += " as " + s.reported_shape;
    }
  }
  out += formatted("  spurious=%d\n", score.spurious);
  return out;
}

}  // namespace camruler::eval
