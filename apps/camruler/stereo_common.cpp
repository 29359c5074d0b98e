#include "stereo_common.h"

#include <cstdio>

namespace camruler::app {

std::optional<cv::Size> parse_corners(const std::string& text) {
  int a = 0, b = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || (x != 'x' && x != 'X') ||
      a < 2 || b < 2)
    return std::nullopt;
  return cv::Size(a, b);
}

std::string fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

}  // namespace camruler::app
