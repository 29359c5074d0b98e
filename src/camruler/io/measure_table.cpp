#include "camruler/io/measure_table.h"

#include "camruler/eval/text_format.h"

namespace camruler::io {
namespace {

using eval::formatted;

// "box h=59.2 ", "cylinder_standing d=66.0 h=168.0 ", "other h<=80.0 " ("h=?" when the height
// cannot be measured from the photo).
std::string solid_flags(const measure::SolidMeasurement& solid, bool height_measured,
                        LengthUnit unit, int decimals) {
  const auto number = [&](double mm) { return formatted("%.*f", decimals, from_mm(mm, unit)); };
  std::string flags = std::string(measure::solid_shape_name(solid.shape)) + " ";
  if (solid.diameter_mm > 0) flags += "d=" + number(solid.diameter_mm) + " ";
  if (!height_measured) return flags + "h=? ";
  return flags + (solid.height_upper_bound ? "h<=" : "h=") + number(solid.height_mm) + " ";
}

std::string object_flags(const measure::ObjectMeasurement& o, LengthUnit unit, int decimals) {
  std::string flags;
  if (o.label != "object") flags += o.label + " ";
  if (o.has_height) flags += o.height_corrected ? "height-corrected " : "has-height ";
  if (o.overhangs_sheet) flags += "overhangs ";
  if (o.touches_image_border) flags += "cut-off ";
  if (o.solid) flags += solid_flags(*o.solid, o.height_measured, unit, decimals);
  return flags;
}

}  // namespace

std::string measure_table_text(const std::string& image_name, const measure::MeasureReport& r,
                               LengthUnit unit) {
  const char* u = unit_suffix(unit).data();
  std::string text =
      image_name + formatted(": %s found (confidence %.2f), %zu object(s), method %s\n",
                             r.reference.name.c_str(), r.sheet ? r.sheet->confidence : 0.0,
                             r.objects.size(), measure::method_name(r.method));
  if (r.objects.empty()) return text;
  text += formatted("  %3s  %9s %9s %9s %9s %9s %11s %9s  %s\n", "id", "length", "width",
                    "extent_x", "extent_y", "diagonal", "area", "+-", "flags");
  const int d = unit == LengthUnit::kMillimetre ? 1 : 3;
  for (const auto& o : r.objects) {
    const auto& m = o.metrics;
    text += formatted("  %3d  %9.*f %9.*f %9.*f %9.*f %9.*f %11.*f %9.*f  ", o.id, d,
                      from_mm(m.length_mm, unit), d, from_mm(m.width_mm, unit), d,
                      from_mm(m.extent_x_mm, unit), d, from_mm(m.extent_y_mm, unit), d,
                      from_mm(m.diagonal_mm, unit), d, area_from_mm2(m.area_mm2, unit), d,
                      from_mm(o.uncertainty_mm, unit));
    text += object_flags(o, unit, d) + "\n";
  }
  text += formatted("  (lengths in %s, area in %s^2)\n", u, u);
  for (const auto& note : r.notes) text += "  note: " + note + "\n";
  return text;
}

}  // namespace camruler::io
