// Test helper: the small files that claim huge images (decompression bombs), made in memory.
// Each would cost gigabytes if decoded; the admission must refuse them from their headers.
#pragma once

#include <cstdint>
#include <vector>

namespace camruler::io::testing {

// A real, tiny baseline JPEG whose frame header is patched to width x height, with one 0xFF fill
// byte before the SOF marker (legal: libjpeg skips it; a hand-written marker walk may not).
std::vector<uint8_t> jpeg_claiming(int width, int height);

// A lossless WebP of one colour (every prefix code has one symbol: no bits per pixel), which
// libwebp decodes in full; width and height up to 16383.
std::vector<uint8_t> webp_of_one_colour(int width, int height);

// A grey 8-bit TIFF of one value, PackBits-compressed (2 bytes per 128 pixels).
std::vector<uint8_t> tiff_of_one_value(int width, int height);

}  // namespace camruler::io::testing
