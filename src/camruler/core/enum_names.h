// parse_* from *_name: every enum with a name function gets its parser by listing its values, so
// the two cannot drift apart (a name added to one is known to the other).
//
//   std::optional<Lighting> parse_lighting(std::string_view name) {
//     return parse_by_name(name, kAllLightings, lighting_name);
//   }
#pragma once

#include <optional>
#include <string_view>

namespace camruler {

// The value whose name is `name` (exact, case-sensitive), nullopt for any other text.
template <class Enum, std::size_t N, class NameFn>
std::optional<Enum> parse_by_name(std::string_view name, const Enum (&all)[N], NameFn name_of) {
  for (Enum value : all)
    if (name == std::string_view(name_of(value))) return value;
  return std::nullopt;
}

}  // namespace camruler
