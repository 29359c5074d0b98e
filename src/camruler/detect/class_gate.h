// A per-class confidence gate as the command line gives it, NAME=VALUE ("A4_Sheet=0.6"): the
// class name (which may itself contain '=') and the threshold that replaces --conf for it.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace camruler::detect {

// nullopt unless there is a name before the last '=' and a number after it. The range of the value
// is the detector's to check (yolo_options_check.h).
std::optional<std::pair<std::string, float>> parse_class_gate(std::string_view text);

}  // namespace camruler::detect
