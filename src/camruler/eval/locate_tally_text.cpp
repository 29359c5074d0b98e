#include "camruler/eval/locate_tally_text.h"

#include "camruler/eval/text_format.h"

#include <algorithm>

namespace camruler::eval {
namespace {

std::string table_row(const char* name, const ErrorSum& s) {
  if (s.n == 0) return formatted("%-22s %8s %8s %8s %8s %5d\n", name, "-", "-", "-", "-", 0);
  return formatted("%-22s %8.3f %8.3f %8.3f %8.3f %5d\n", name, s.dx / s.n, s.dy / s.n, s.err / s.n,
                   s.worst, s.n);
}

std::string three(const std::optional<CentreError>& e) {
  return e ? formatted("%7.2f %7.2f %7.2f", e->dx, e->dy, e->err) : "        -";
}

std::string matched_row(const std::string& name, size_t index, double tilt_deg,
                        const TrueBox& truth, const BoxScore& s) {
  const std::string pose = s.pose ? formatted("%6.2f", s.pose->err) : "     -";
  const std::string dims =
      s.size ? formatted("%5.2f %5.2f %5.2f", s.size->dx, s.size->dy, *s.height_error_mm) : "-";
  return formatted("%-5s %-3zu %6.1f %6.1f | %7.2f %7.2f %7.2f | %-23s | %-6s | %-23s | %s%s%s\n",
                   name.c_str(), index + 1, tilt_deg, truth.height_mm, s.naive.dx, s.naive.dy,
                   s.naive.err, three(s.uniform).c_str(), pose.c_str(), three(s.cuboid).c_str(),
                   dims.c_str(), truth.on_board ? "" : "  (off the board)",
                   s.reliable ? "" : "  (unreliable)");
}

}  // namespace

std::string locate_row_header() {
  return formatted("%-5s %-3s %6s %6s | %-23s | %-23s | %-6s | %-23s | %s\n", "image", "obj",
                   "tilt", "h_mm", "naive dx dy err", "uniform V_ul dx dy err", "corr",
                   "cuboid dx dy err", "cuboid L W H err");
}

std::string locate_scene_rows(const std::string& name, double tilt_deg,
                              const std::vector<TrueBox>& truths, const LocateSceneScore& score,
                              const plane::LocateReport& report, bool quiet) {
  std::string text;
  for (size_t t = 0; t < truths.size() && t < score.boxes.size(); ++t) {
    const TrueBox& truth = truths[t];
    if (score.boxes[t].object < 0)
      text += formatted("%-5s %-3zu %6.1f %6.1f | missed%s\n", name.c_str(), t + 1, tilt_deg,
                        truth.height_mm, truth.on_board ? "" : " (off the board)");
    else if (!quiet)
      text += matched_row(name, t, tilt_deg, truth, score.boxes[t]);
  }
  if (quiet) return text;
  for (int o : score.spurious) {
    const plane::LocatedObject& ob = report.objects[size_t(o)];
    text +=
        formatted("%-5s spurious object at (%.1f, %.1f) mm, box %dx%d px at (%d, %d)\n",
                  name.c_str(), ob.naive_center_mm.x, ob.naive_center_mm.y, ob.box_in_image.width,
                  ob.box_in_image.height, ob.box_in_image.x, ob.box_in_image.y);
  }
  return text;
}

std::string locate_table_text(const LocateTally& t, bool height_from_edges,
                              const std::string& anchor) {
  std::string text = formatted(
      "\nTable 3 (ours): mean absolute error on the plane, mm, over %d boxes in %d images\n",
      t.naive.n, t.scenes + t.no_board);
  text += formatted("%-22s %8s %8s %8s %8s %5s\n", "method", "dx", "dy", "error", "worst", "n");
  text += table_row("naive (silhouette)", t.naive) + table_row("naive, ratio r only", t.ratio) +
          table_row("M-Calib uniform V_ul", t.corrected) +
          table_row("M-Calib corrected", t.corrected_pose) + table_row("cuboid fit", t.cuboid) +
          table_row("  uniform, reliable only", t.corrected_reliable) +
          table_row("  corrected, reliable", t.pose_reliable) +
          table_row("  cuboid, reliable only", t.cuboid_reliable);
  if (t.truths_off > 0)
    text += table_row("  corrected, on board", t.pose_on) +
            table_row("  corrected, off board", t.pose_off) +
            table_row("  cuboid, on board", t.cuboid_on) +
            table_row("  cuboid, off board", t.cuboid_off);
  text += formatted(
      "M-Calib corrected = the top face brought down by the pose from the height %s; M-Calib "
      "uniform V_ul = the paper's uniform image shift (anchor %s)\n",
      height_from_edges ? "fitted to E_u and E_l" : "read from V_ul", anchor.c_str());
  text += "paper (Table 3): traditional 12.54, regression 2.34, M-Calib 1.55 mm\n";
  if (t.size_err.n)
    text += formatted("cuboid size: mean |dL| %.3f  |dW| %.3f  |dH| %.3f mm\n",
                      t.size_err.dx / t.size_err.n, t.size_err.dy / t.size_err.n,
                      t.height_err.dx / t.height_err.n);
  text += formatted(
      "boxes %d (%d off the board), missed %d, spurious %d, unreliable %d, boards not found %d; "
      "locate %.1f ms/image mean\n",
      t.truths, t.truths_off, t.missed, t.spurious, t.unreliable, t.no_board,
      t.locate_ms / std::max(1, t.scenes));
  return text;
}

}  // namespace camruler::eval
