// What the user put in the scene as a scale reference: a rectangle of known size (paper sheet,
// ID card, anything W x H mm) or a disc of known diameter (a coin).
//
//   auto spec = parse_reference_spec("a4");                // 210 x 297 mm rectangle
//   auto coin = parse_reference_spec("disc:24.26");        // US quarter, scale only
//   auto right = parse_reference_spec("disc:24.75@right");  // the rightmost of several discs
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace camruler {

enum class ReferenceShape { kRectangle, kDisc };

// Which of several discs in the photo is the reference: by place in the photo (the disc whose
// centre lies furthest that way; top-left etc. by x + y in the photo's own proportions), by
// size, or the disc under a pixel position. kAny: the only disc there is.
enum class DiscPosition {
  kAny,
  kLeft,
  kRight,
  kTop,
  kBottom,
  kTopLeft,
  kTopRight,
  kBottomLeft,
  kBottomRight,
  kLargest,
  kSmallest,
  kAtPixel,
};

// The word after '@' ("top-left"); "" for kAny, "X,Y" is not named.
std::string_view disc_position_name(DiscPosition position);
std::optional<DiscPosition> parse_disc_position(std::string_view name);  // the inverse

inline constexpr double kMaxReferenceSideMm = 2000.0;  // larger is not a reference on a table

struct ReferenceSpec {
  std::string name = "a4";  // as the user wrote it, normalised to lower case
  ReferenceShape shape = ReferenceShape::kRectangle;
  // Rectangle: short and long side in mm (short_mm <= long_mm). Disc: both equal the diameter.
  double short_mm = 210.0;
  double long_mm = 297.0;
  DiscPosition disc_position = DiscPosition::kAny;  // discs only
  double disc_at_x_px = 0, disc_at_y_px = 0;        // kAtPixel: in the photo's pixels

  bool is_disc() const { return shape == ReferenceShape::kDisc; }
  double aspect() const { return long_mm / short_mm; }  // >= 1
};

// Accepts a4 a3 a5 letter legal card, "WxH" in mm (e.g. "100x150", either order, each side at
// most kMaxReferenceSideMm) and "disc:D" with D in mm, optionally "disc:D@POSITION" with POSITION
// one of left right top bottom top-left top-right bottom-left bottom-right largest smallest, or
// "X,Y" (a pixel position in the photo). On failure returns nullopt and, if `error` is given, a
// sentence saying what is accepted.
std::optional<ReferenceSpec> parse_reference_spec(std::string_view text,
                                                  std::string* error = nullptr);

}  // namespace camruler
