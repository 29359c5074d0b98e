#include "camruler/io/locate_text.h"

#include "camruler/eval/text_format.h"

#include <optional>

namespace camruler::io {
namespace {

std::string point_or_dash(const std::optional<cv::Point2d>& p) {
  if (!p) return "        -        ";
  return eval::formatted("(%7.2f, %7.2f)", p->x, p->y);
}

const char* pose_name(const plane::LocateReport& report) {
  if (!report.pose_known) return "unknown";
  return report.pose_from_given_intrinsics ? "from given intrinsics" : "estimated";
}

std::string object_row(const plane::LocatedObject& o) {
  std::string dims = "-";
  if (o.cuboid)
    dims = eval::formatted("%.1f x %.1f x %.1f", o.cuboid->length_mm, o.cuboid->width_mm,
                           o.cuboid->height_mm);
  const auto cuboid_centre =
      o.cuboid ? std::optional<cv::Point2d>(o.cuboid->center_in_plane) : std::nullopt;
  std::string row = eval::formatted(
      "%-3d %s %s %s %s %s%s\n", o.id, point_or_dash(o.naive_center_mm).c_str(),
      point_or_dash(o.corrected_center_mm).c_str(),
      point_or_dash(o.uniform_shift_center_mm).c_str(), point_or_dash(cuboid_centre).c_str(),
      dims.c_str(), o.reliable ? "" : "  (unreliable)");
  for (const std::string& w : o.warnings) row += "    note: " + w + "\n";
  return row;
}

}  // namespace

std::string locate_report_text(const plane::LocateReport& report,
                               const plane::PlaneCalibration& calibration) {
  std::string text;
  if (!report.note.empty()) text += "note: " + report.note + "\n";
  text += eval::formatted("%zu object(s) (%s); plane mm, origin %s; pose %s; %.0f ms\n",
                          report.objects.size(), report.object_finder.c_str(),
                          plane::origin_corner_name(calibration.origin), pose_name(report),
                          report.timings.total_ms);
  // "corrected" is M-Calib's corrected centre (from the pose and the edges' height when the pose
  // is known); "uniform V_ul" the paper's literal uniform image shift, beside it.
  text += eval::formatted("%-3s %-19s %-19s %-19s %-19s %s\n", "id", "naive", "corrected",
                          "uniform V_ul", "cuboid", "cuboid L x W x H mm");
  for (const plane::LocatedObject& o : report.objects) text += object_row(o);
  return text;
}

}  // namespace camruler::io
