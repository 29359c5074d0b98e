// JPEG reading through libjpeg-turbo itself, so that the size checked before decoding is the
// size the decoder will produce, a truncated file gives the rows it holds, and large photos can
// be decoded at half size by the DCT (no full-size pass).
//
//   auto header = read_jpeg_header(bytes);       // width, height, how much data it needs
//   auto image = decode_jpeg(bytes, 2);          // half size; image->rows_with_data < rows:
//   truncated
#pragma once

#include "camruler/io/load_error.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <span>
#include <variant>
#include <vector>

namespace camruler::io {

struct JpegHeader {
  int width = 0;  // as stored, before EXIF orientation
  int height = 0;
  int components = 0;
  bool progressive = false;
  // Huffman-coded data spends at least one bit on every 8x8 block of every component, so a
  // complete file is never smaller than min_bytes; arithmetic coding has no such floor (0).
  long long min_bytes = 0;
};

struct DecodedJpeg {
  cv::Mat bgr;          // CV_8UC3, as stored (EXIF orientation not applied)
  int orientation = 1;  // EXIF orientation tag of the file, 1..8
  bool truncated = false;
  // Leading rows of bgr decoded from data; the rows below them are grey. When a progressive file
  // ends after its first scan every row has data, but less detail (detail_reduced).
  int rows_with_data = 0;
  bool detail_reduced = false;
};

// The header as libjpeg reads it (it skips fill bytes and unknown markers as the decoder will).
// Errors: kNotAnImage, or kTruncated when the file ends before the image data.
std::variant<JpegHeader, LoadError> read_jpeg_header(std::span<const uint8_t> bytes);

// scale_denom 1 (full size) or 2 (half size, each side rounded up). Errors as read_jpeg_header,
// plus kTruncated when not one row decodes. Messages have no file name: the caller adds it.
std::variant<DecodedJpeg, LoadError> decode_jpeg(std::span<const uint8_t> bytes, int scale_denom);

}  // namespace camruler::io
