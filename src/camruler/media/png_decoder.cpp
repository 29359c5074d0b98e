#include "camruler/media/png_decoder.h"

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <vector>

namespace camruler::media {

namespace {

struct ByteSource {
  std::span<const uint8_t> bytes;
  size_t offset = 0;
};

void read_from_memory(png_structp png, png_bytep out, png_size_t length) {
  auto* source = static_cast<ByteSource*>(png_get_io_ptr(png));
  if (source->bytes.size() - source->offset < length) png_error(png, "the PNG ends early");
  std::copy_n(source->bytes.data() + source->offset, length, out);
  source->offset += length;
}

// libpng reports errors by longjmp; warnings are not errors here.
void ignore_warning(png_structp, png_const_charp) {}

// The transformations that make any PNG 8-bit BGR, as OpenCV's own PNG decoder sets them.
void request_bgr8(png_structp png, png_infop info) {
  const int color_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  if (bit_depth == 16) png_set_strip_16(png);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((color_type & PNG_COLOR_MASK_COLOR) == 0 && bit_depth < 8)
    png_set_expand_gray_1_2_4_to_8(png);
  if (color_type & PNG_COLOR_MASK_COLOR)
    png_set_bgr(png);
  else
    png_set_gray_to_rgb(png);
  png_set_strip_alpha(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
}

// Reads the whole image into bgr; false on any libpng error (which longjmps back here, so this
// function keeps no state of its own that the jump could leave half-updated).
bool read_png(png_structp png, png_infop info, ByteSource& source, cv::Mat& bgr,
              std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, &source, read_from_memory);
  png_read_info(png, info);
  request_bgr8(png, info);
  if (png_get_channels(png, info) != 3 || png_get_bit_depth(png, info) != 8)
    png_error(png, "unexpected PNG layout after the transformations");
  bgr.create(int(png_get_image_height(png, info)), int(png_get_image_width(png, info)), CV_8UC3);
  rows.resize(size_t(bgr.rows));
  for (int y = 0; y < bgr.rows; ++y) rows[size_t(y)] = bgr.ptr<png_byte>(y);
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  return true;
}

}  // namespace

cv::Mat decode_png(std::span<const uint8_t> bytes) {
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) return {};
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, ignore_warning);
  if (!png) return {};
  png_infop info = png_create_info_struct(png);
  ByteSource source{bytes};
  cv::Mat bgr;
  std::vector<png_bytep> rows;
  const bool ok = info && read_png(png, info, source, bgr, rows);
  png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  return ok ? bgr : cv::Mat();
}

}  // namespace camruler::media
