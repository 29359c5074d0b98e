// WebP decoding by libwebp directly, so that reading a user's WebP photo needs no OpenCV
// imgcodecs. Gives the pixels cv::imdecode gives with cv::IMREAD_COLOR (OpenCV decodes WebP with
// the same libwebp call): BGR, 8 bits, alpha dropped.
//
//   cv::Mat bgr = camruler::media::decode_webp(bytes);   // empty when the bytes are no WebP
//
// Callers bound the image's size before decoding (io/image_admission.h reads the header first).
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <span>

namespace camruler::media {

// CV_8UC3, or empty when the bytes are not a valid WebP still image.
cv::Mat decode_webp(std::span<const uint8_t> bytes);

}  // namespace camruler::media
