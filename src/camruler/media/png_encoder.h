// PNG encoding by libpng with OpenCV's settings: without a compression level, zlib's fastest
// level with the "sub" filter and run-length strategy (cv::imencode's default); with one
// (0..9, as cv::IMWRITE_PNG_COMPRESSION), that level with zlib's default strategy.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <vector>

namespace camruler::media {

// `image` 8-bit with 1 (grey), 3 (BGR) or 4 (BGRA) channels; compression_level -1 (OpenCV's
// default) or 0..9 (clamped). nullopt for any other image or when libpng fails.
std::optional<std::vector<uint8_t>> encode_png(const cv::Mat& image, int compression_level = -1);

}  // namespace camruler::media
