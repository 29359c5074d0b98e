#include "camruler/media/png_encoder.h"

#include <png.h>
#include <zlib.h>

#include <algorithm>

namespace camruler::media {
namespace {

void append_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}

void no_flush(png_structp) {}

int color_type_of(int channels) {
  if (channels == 1) return PNG_COLOR_TYPE_GRAY;
  return channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA;
}

// libpng reports errors by longjmp to the setjmp below: the rows and the output live in the
// caller's frame, so the jump skips no destructor.
bool encode_guarded(png_structp png, png_infop info, const cv::Mat& image, int level,
                    std::vector<png_bytep>& rows, std::vector<uint8_t>& out) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, &out, append_bytes, no_flush);
  if (level >= 0) {
    png_set_compression_level(png, level);
    png_set_compression_strategy(png, Z_DEFAULT_STRATEGY);
  } else {
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_compression_level(png, Z_BEST_SPEED);
    png_set_compression_strategy(png, Z_RLE);
  }
  png_set_IHDR(png, info, png_uint_32(image.cols), png_uint_32(image.rows), 8,
               color_type_of(image.channels()), PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_bgr(png);
  for (int y = 0; y < image.rows; ++y)
    rows[size_t(y)] = const_cast<png_bytep>(image.ptr<uint8_t>(y));
  png_write_image(png, rows.data());
  png_write_end(png, info);
  return true;
}

}  // namespace

std::optional<std::vector<uint8_t>> encode_png(const cv::Mat& image, int compression_level) {
  const int channels = image.channels();
  if (image.empty() || image.depth() != CV_8U || (channels != 1 && channels != 3 && channels != 4))
    return std::nullopt;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return std::nullopt;
  png_infop info = png_create_info_struct(png);
  std::vector<png_bytep> rows(size_t(image.rows));
  std::vector<uint8_t> out;
  const int level = compression_level < 0 ? -1 : std::min(compression_level, 9);
  const bool ok = info && encode_guarded(png, info, image, level, rows, out);
  png_destroy_write_struct(&png, info ? &info : nullptr);
  if (!ok) return std::nullopt;
  return out;
}

}  // namespace camruler::media
