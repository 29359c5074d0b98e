// JPEG encoding by libjpeg with OpenCV's settings (jpeg_set_defaults, then the quality with
// baseline tables): the same bytes cv::imencode(".jpg", ...) gives for the same image and quality.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <vector>

namespace camruler::media {

// `image` 8-bit with 1 (grey), 3 (BGR) or 4 (BGRA; alpha dropped) channels; quality 0..100
// (clamped). nullopt for any other image or when libjpeg fails.
std::optional<std::vector<uint8_t>> encode_jpeg(const cv::Mat& image, int quality = 95);

}  // namespace camruler::media
