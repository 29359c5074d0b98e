#include "camruler/core/reference_spec.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <utility>

namespace camruler {
namespace {

struct NamedSize {
  std::string_view name;
  double short_mm;
  double long_mm;
};

constexpr std::array<NamedSize, 6> kNamedSizes{{
    {"a4", 210.0, 297.0},
    {"a3", 297.0, 420.0},
    {"a5", 148.0, 210.0},
    {"letter", 215.9, 279.4},
    {"legal", 215.9, 355.6},
    {"card", 53.98, 85.60},  // ISO/IEC 7810 ID-1
}};

std::optional<double> parse_number(std::string_view text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<double> parse_positive(std::string_view text) {
  auto value = parse_number(text);
  if (!value || !(*value > 0.0)) return std::nullopt;
  return value;
}

constexpr std::array<std::pair<DiscPosition, std::string_view>, 10> kPositionNames{{
    {DiscPosition::kLeft, "left"},
    {DiscPosition::kRight, "right"},
    {DiscPosition::kTop, "top"},
    {DiscPosition::kBottom, "bottom"},
    {DiscPosition::kTopLeft, "top-left"},
    {DiscPosition::kTopRight, "top-right"},
    {DiscPosition::kBottomLeft, "bottom-left"},
    {DiscPosition::kBottomRight, "bottom-right"},
    {DiscPosition::kLargest, "largest"},
    {DiscPosition::kSmallest, "smallest"},
}};

// "right", "top-left", "1200,830"; false when it is none of them.
bool parse_disc_position(std::string_view text, ReferenceSpec& spec) {
  for (const auto& [position, name] : kPositionNames)
    if (text == name) {
      spec.disc_position = position;
      return true;
    }
  const size_t comma = text.find(',');
  if (comma == std::string_view::npos) return false;
  auto x = parse_number(text.substr(0, comma)), y = parse_number(text.substr(comma + 1));
  if (!x || !y || *x < 0 || *y < 0 || *x > 1e6 || *y > 1e6) return false;
  spec.disc_position = DiscPosition::kAtPixel;
  spec.disc_at_x_px = *x;
  spec.disc_at_y_px = *y;
  return true;
}

std::optional<ReferenceSpec> parse_disc(std::string_view text, ReferenceSpec spec,
                                        std::string* error) {
  const size_t at = text.find('@');
  auto d = parse_positive(text.substr(0, at));
  if (!d) return std::nullopt;
  if (*d > kMaxReferenceSideMm) {
    if (error) *error = "the disc's diameter must be at most 2000 mm";
    return std::nullopt;
  }
  spec.shape = ReferenceShape::kDisc;
  spec.short_mm = spec.long_mm = *d;
  if (at != std::string_view::npos && !parse_disc_position(text.substr(at + 1), spec)) {
    if (error)
      *error = "unknown disc position '" + std::string(text.substr(at + 1)) +
               "': use left, right, top, bottom, top-left, top-right, bottom-left, bottom-right, "
               "largest, smallest or X,Y (a pixel position, e.g. disc:24.26@1200,830)";
    return std::nullopt;
  }
  return spec;
}

}  // namespace

std::string_view disc_position_name(DiscPosition position) {
  for (const auto& [p, name] : kPositionNames)
    if (p == position) return name;
  return "";
}

std::optional<DiscPosition> parse_disc_position(std::string_view name) {
  for (const auto& [position, position_name] : kPositionNames)
    if (name == position_name) return position;
  return std::nullopt;
}

std::optional<ReferenceSpec> parse_reference_spec(std::string_view raw, std::string* error) {
  std::string text(raw);
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  ReferenceSpec spec;
  spec.name = text;
  for (const NamedSize& named : kNamedSizes) {
    if (text == named.name) {
      spec.short_mm = named.short_mm;
      spec.long_mm = named.long_mm;
      return spec;
    }
  }
  if (text.rfind("disc:", 0) == 0) {
    std::string why;
    if (auto disc = parse_disc(std::string_view(text).substr(5), spec, &why)) return disc;
    if (!why.empty()) {
      if (error) *error = why;
      return std::nullopt;
    }
  } else if (auto x = text.find('x'); x != std::string::npos) {
    auto w = parse_positive(std::string_view(text).substr(0, x));
    auto h = parse_positive(std::string_view(text).substr(x + 1));
    if (w && h && std::max(*w, *h) > kMaxReferenceSideMm) {
      if (error) *error = "the reference's sides must be at most 2000 mm (2 m)";
      return std::nullopt;
    }
    if (w && h) {
      spec.short_mm = std::min(*w, *h);
      spec.long_mm = std::max(*w, *h);
      return spec;
    }
  }
  if (error) {
    *error = "unknown reference '" + std::string(raw) +
             "': use a4, a3, a5, letter, legal, card, WxH in mm (e.g. 100x150) or disc:DIAMETER_MM "
             "(e.g. disc:24.26, or disc:24.26@left to choose among several discs)";
  }
  return std::nullopt;
}

}  // namespace camruler
