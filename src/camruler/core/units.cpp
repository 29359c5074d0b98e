#include "camruler/core/units.h"

namespace camruler {

std::optional<LengthUnit> parse_length_unit(std::string_view text) {
  if (text == "mm") return LengthUnit::kMillimetre;
  if (text == "cm") return LengthUnit::kCentimetre;
  if (text == "in" || text == "inch") return LengthUnit::kInch;
  return std::nullopt;
}

std::string_view unit_suffix(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMillimetre:
      return "mm";
    case LengthUnit::kCentimetre:
      return "cm";
    case LengthUnit::kInch:
      return "in";
  }
  return "mm";
}

double mm_per_unit(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMillimetre:
      return 1.0;
    case LengthUnit::kCentimetre:
      return 10.0;
    case LengthUnit::kInch:
      return 25.4;
  }
  return 1.0;
}

}  // namespace camruler
