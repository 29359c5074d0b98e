// printf-style formatting into a std::string, for the evaluation tables' lines.
#pragma once

#include <string>

namespace camruler::eval {

// One line or a few: longer results are cut at 1023 characters.
std::string formatted(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

}  // namespace camruler::eval
