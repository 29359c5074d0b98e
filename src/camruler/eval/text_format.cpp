#include "camruler/eval/text_format.h"

#include <cstdarg>
#include <cstdio>

namespace camruler::eval {

std::string formatted(const char* fmt, ...) {
  char buffer[1024];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}

}  // namespace camruler::eval
