#include "stereo_common.h"

#include "camruler/io/image_loader.h"

#include <opencv2/imgproc.hpp>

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

std::optional<cv::Mat> load_gray(const std::string& path) {
  auto loaded = io::load_image(path);
  if (!std::holds_alternative<cv::Mat>(loaded)) return std::nullopt;
  cv::Mat gray;
  cv::cvtColor(std::get<cv::Mat>(loaded), gray, cv::COLOR_BGR2GRAY);
  return gray;
}

}  // namespace camruler::app
