// What the user put in the scene as a scale reference: a rectangle of known size (paper sheet,
// ID card, anything W x H mm) or a disc of known diameter (a coin).
//
//   auto spec = parse_reference_spec("a4");          // 210 x 297 mm rectangle
//   auto coin = parse_reference_spec("disc:24.26");  // US quarter, scale only
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace camruler {

enum class ReferenceShape { kRectangle, kDisc };

struct ReferenceSpec {
  std::string name = "a4";  // as the user wrote it, normalised to lower case
  ReferenceShape shape = ReferenceShape::kRectangle;
  // Rectangle: short and long side in mm (short_mm <= long_mm). Disc: both equal the diameter.
  double short_mm = 210.0;
  double long_mm = 297.0;

  bool is_disc() const { return shape == ReferenceShape::kDisc; }
  double aspect() const { return long_mm / short_mm; }  // >= 1
};

// Accepts a4 a3 a5 letter legal card, "WxH" in mm (e.g. "100x150", either order) and
// "disc:D" with D in mm. On failure returns nullopt and, if `error` is given, a sentence saying
// what is accepted.
std::optional<ReferenceSpec> parse_reference_spec(std::string_view text,
                                                  std::string* error = nullptr);

}  // namespace camruler
