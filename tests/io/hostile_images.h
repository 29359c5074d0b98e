// Test helper (header only: the io and server tests both use it): the small files that claim huge
// images (decompression bombs), made in memory. Each would cost gigabytes if decoded; the admission
// must refuse them from their headers.
#pragma once

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace camruler::io::testing {
namespace detail {

// Bits packed from the least significant end, as VP8L reads them.
struct BitWriter {
  std::vector<uint8_t> bytes;
  int used = 8;
  void put(uint32_t value, int bits) {
    for (int i = 0; i < bits; ++i) {
      if (used == 8) {
        bytes.push_back(0);
        used = 0;
      }
      bytes.back() |= uint8_t(((value >> i) & 1u) << used++);
    }
  }
};

inline void put_le32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
}
inline void put_le16(std::vector<uint8_t>& out, uint16_t v) {
  out.push_back(uint8_t(v));
  out.push_back(uint8_t(v >> 8));
}

}  // namespace detail

// A real, tiny baseline JPEG whose frame header is patched to width x height, with one 0xFF fill
// byte before the SOF marker (legal: libjpeg skips it; a hand-written marker walk may not).
inline std::vector<uint8_t> jpeg_claiming(int width, int height) {
  std::vector<uint8_t> jpeg;
  cv::imencode(".jpg", cv::Mat(8, 8, CV_8UC3, cv::Scalar(90, 120, 150)), jpeg);
  for (size_t i = 2; i + 9 < jpeg.size(); ++i) {
    if (jpeg[i] == 0xFF && jpeg[i + 1] == 0xC0) {
      jpeg[i + 5] = uint8_t(height >> 8);
      jpeg[i + 6] = uint8_t(height);
      jpeg[i + 7] = uint8_t(width >> 8);
      jpeg[i + 8] = uint8_t(width);
      jpeg.insert(jpeg.begin() + long(i), 0xFF);
      break;
    }
  }
  return jpeg;
}

// A lossless WebP of one colour (every prefix code has one symbol: no bits per pixel), which
// libwebp decodes in full; width and height up to 16383.
inline std::vector<uint8_t> webp_of_one_colour(int width, int height) {
  detail::BitWriter bits;
  bits.put(0x2F, 8);  // VP8L signature
  bits.put(uint32_t(width - 1), 14);
  bits.put(uint32_t(height - 1), 14);
  bits.put(0, 1);  // no alpha
  bits.put(0, 3);  // version 0
  bits.put(0, 1);  // no transform
  bits.put(0, 1);  // no colour cache
  bits.put(0, 1);  // one prefix-code group
  // Five simple prefix codes (green, red, blue, alpha, distance), each of one 8-bit symbol.
  const uint32_t symbols[5] = {150, 120, 90, 255, 0};
  for (uint32_t s : symbols) {
    bits.put(1, 1);  // simple code
    bits.put(0, 1);  // one symbol
    bits.put(1, 1);  // 8-bit symbol
    bits.put(s, 8);
  }
  std::vector<uint8_t> chunk = bits.bytes;
  if (chunk.size() % 2) chunk.push_back(0);
  std::vector<uint8_t> out = {'R', 'I', 'F', 'F'};
  detail::put_le32(out, uint32_t(4 + 8 + chunk.size()));
  for (char c : std::string("WEBPVP8L")) out.push_back(uint8_t(c));
  detail::put_le32(out, uint32_t(bits.bytes.size()));
  out.insert(out.end(), chunk.begin(), chunk.end());
  return out;
}

// A grey 8-bit TIFF of one value, PackBits-compressed (2 bytes per 128 pixels).
inline std::vector<uint8_t> tiff_of_one_value(int width, int height) {
  std::vector<uint8_t> row;  // PackBits: each row packed on its own
  for (int left = width; left > 0; left -= 128) {
    const int run = std::min(left, 128);
    row.push_back(uint8_t(257 - run));  // -(run - 1) as a signed byte
    row.push_back(200);
  }
  const uint32_t strip_bytes = uint32_t(row.size()) * uint32_t(height);
  std::vector<uint8_t> out = {'I', 'I', 42, 0};
  detail::put_le32(out, 8);  // the first directory follows the header
  struct Entry {
    uint16_t tag, type;
    uint32_t value;
  };
  const uint32_t data_at = 8 + 2 + 9 * 12 + 4;
  const Entry entries[] = {{256, 4, uint32_t(width)},
                           {257, 4, uint32_t(height)},
                           {258, 3, 8},
                           {259, 3, 32773},
                           {262, 3, 1},
                           {273, 4, data_at},
                           {277, 3, 1},
                           {278, 4, uint32_t(height)},
                           {279, 4, strip_bytes}};
  detail::put_le16(out, 9);
  for (const Entry& e : entries) {
    detail::put_le16(out, e.tag);
    detail::put_le16(out, e.type);
    detail::put_le32(out, 1);
    detail::put_le32(out, e.value);  // SHORT values sit in the low bytes (little-endian)
  }
  detail::put_le32(out, 0);  // no next directory
  for (int y = 0; y < height; ++y) out.insert(out.end(), row.begin(), row.end());
  return out;
}

}  // namespace camruler::io::testing
