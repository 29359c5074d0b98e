#include "camruler/detect/class_gate.h"

#include <stdexcept>

namespace camruler::detect {

std::optional<std::pair<std::string, float>> parse_class_gate(std::string_view text) {
  const auto eq = text.rfind('=');
  if (eq == std::string_view::npos || eq == 0) return std::nullopt;
  // std::stof as before: leading spaces and a trailing rest ("0.6x") are accepted, as a user of
  // the command line has always been able to write them.
  try {
    return std::pair{std::string(text.substr(0, eq)), std::stof(std::string(text.substr(eq + 1)))};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace camruler::detect
