#include "camruler/core/reference_spec.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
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

std::optional<double> parse_positive(std::string_view text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !(value > 0.0) || value > 1e5) return std::nullopt;
  return value;
}

}  // namespace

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
    if (auto d = parse_positive(std::string_view(text).substr(5))) {
      spec.shape = ReferenceShape::kDisc;
      spec.short_mm = spec.long_mm = *d;
      return spec;
    }
  }
  if (auto x = text.find('x'); x != std::string::npos) {
    auto w = parse_positive(std::string_view(text).substr(0, x));
    auto h = parse_positive(std::string_view(text).substr(x + 1));
    if (w && h) {
      spec.short_mm = std::min(*w, *h);
      spec.long_mm = std::max(*w, *h);
      return spec;
    }
  }
  if (error) {
    *error = "unknown reference '" + std::string(raw) +
             "': use a4, a3, a5, letter, legal, card, WxH in mm (e.g. 100x150) or disc:DIAMETER_MM "
             "(e.g. disc:24.26)";
  }
  return std::nullopt;
}

}  // namespace camruler
