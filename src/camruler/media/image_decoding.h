// Reading images in commands that are not about photos (datasets, synthetic round trips): the
// contracts of cv::imdecode and cv::imread, through the OpenCV media plugin (opencv_media.h), so
// a program that never calls these never loads OpenCV's imgcodecs. Photos from users go through
// io::load_image instead (admission limits, libjpeg directly, reduced decoding).
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>  // OpenCV's flag ids only

#include <cstdint>
#include <span>
#include <string>

namespace camruler::media {

// An empty image when the bytes are not a readable image or the plugin cannot be loaded
// (opencv_media_problem() says which).
cv::Mat decode_image(std::span<const uint8_t> bytes, int flags = cv::IMREAD_COLOR);
cv::Mat read_image(const std::string& path, int flags = cv::IMREAD_COLOR);

}  // namespace camruler::media
