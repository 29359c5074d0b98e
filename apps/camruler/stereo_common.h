// Helpers shared by the calibrate and stereo commands: board option parsing, text formatting.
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

}  // namespace camruler::app
