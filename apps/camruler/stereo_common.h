// Helpers shared by the calibrate and stereo commands: board option parsing, text formatting,
// grey images.
#pragma once

#include "camruler/stereo/board_calibration.h"

#include <optional>
#include <string>

namespace camruler::app {

// "9x6" -> 9 x 6 inner corners; nullopt when malformed.
std::optional<cv::Size> parse_corners(const std::string& text);
// "640x480" style, same parser.
inline std::optional<cv::Size> parse_size(const std::string& text) {
  return parse_corners(text);
}
std::string fixed(double value, int decimals);

// The image at `path` in grey (CV_8UC1), or nullopt when it cannot be read.
std::optional<cv::Mat> load_gray(const std::string& path);

}  // namespace camruler::app
