// Portable float maps (PFM, one channel "Pf"): Middlebury's true disparities. Rows are stored
// bottom to top; a positive scale means big-endian samples. Infinity marks unknown pixels.
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <string>

namespace camruler::io {

// CV_32F, rows top to bottom; nullopt when the file is not a one-channel PFM, is cut short, or
// declares more pixels than it holds.
std::optional<cv::Mat> read_pfm(const std::string& path);

}  // namespace camruler::io
