// Length units for output. All library code works in millimetres; conversion happens only when a
// report is printed or serialised.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace camruler {

enum class LengthUnit { kMillimetre, kCentimetre, kInch };

// "mm", "cm", "in" (also "inch"); nullopt for anything else.
std::optional<LengthUnit> parse_length_unit(std::string_view text);
std::string_view unit_suffix(LengthUnit unit);
// Millimetres per one `unit` (1, 10, 25.4).
double mm_per_unit(LengthUnit unit);
inline double from_mm(double mm, LengthUnit unit) {
  return mm / mm_per_unit(unit);
}
inline double area_from_mm2(double mm2, LengthUnit unit) {
  return mm2 / (mm_per_unit(unit) * mm_per_unit(unit));
}

}  // namespace camruler
