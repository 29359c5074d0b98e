// PNG decoding by libpng directly, so that reading a user's PNG photo needs no OpenCV imgcodecs
// (and none of the libraries it drags in at start-up). Gives the pixels cv::imdecode gives with
// cv::IMREAD_COLOR: BGR, 8 bits (16-bit samples keep their high byte), grey and palette images
// expanded to three channels, alpha dropped (not composited).
//
//   cv::Mat bgr = camruler::media::decode_png(bytes);   // empty when the bytes are no PNG
//
// Callers bound the image's size before decoding (io/image_admission.h reads the header first);
// this decoder allocates width x height x 3 bytes. Does not apply an eXIf orientation.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <span>

namespace camruler::media {

// CV_8UC3, or empty when the bytes are not a complete, valid PNG.
cv::Mat decode_png(std::span<const uint8_t> bytes);

}  // namespace camruler::media
