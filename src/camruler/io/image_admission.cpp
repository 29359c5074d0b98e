#include "camruler/io/image_admission.h"

#include "camruler/io/jpeg_decoder.h"

#include <png.h>
#include <tiffio.h>
#include <webp/decode.h>

#include <algorithm>
#include <csetjmp>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace camruler::io {
namespace {

LoadError not_readable(ImageFormat format, const std::string& why) {
  return {LoadErrorKind::kNotAnImage,
          std::string("not a readable ") + format_name(format) + " (" + why + ")"};
}

// --- PNG: libpng's own IHDR reading (it checks the signature, CRC and field ranges). ---------

struct PngReader {
  std::span<const uint8_t> bytes;
  size_t at = 0;
  png_structp png = nullptr;
  png_infop info = nullptr;
  char message[160] = {};

  ~PngReader() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

void png_on_error(png_structp png, png_const_charp message) {
  auto* r = static_cast<PngReader*>(png_get_error_ptr(png));
  std::snprintf(r->message, sizeof r->message, "%s", message);
  png_longjmp(png, 1);
}

void png_on_warning(png_structp, png_const_charp) {}

void png_read_bytes(png_structp png, png_bytep out, size_t n) {
  auto* r = static_cast<PngReader*>(png_get_io_ptr(png));
  if (n > r->bytes.size() - r->at) png_error(png, "the file ends inside the header");
  std::memcpy(out, r->bytes.data() + r->at, n);
  r->at += n;
}

// No locals with destructors: png_longjmp comes back to the setjmp here.
bool png_read_header_guarded(PngReader& r, png_uint_32& w, png_uint_32& h) {
  if (setjmp(png_jmpbuf(r.png))) return false;
  png_set_read_fn(r.png, &r, png_read_bytes);
  png_read_info(r.png, r.info);
  w = png_get_image_width(r.png, r.info);
  h = png_get_image_height(r.png, r.info);
  return true;
}

std::variant<ImageHeader, LoadError> png_header(std::span<const uint8_t> bytes) {
  PngReader r;
  r.bytes = bytes;
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r, png_on_error, png_on_warning);
  if (r.png) r.info = png_create_info_struct(r.png);
  if (!r.png || !r.info) return not_readable(ImageFormat::kPng, "out of memory");
  png_uint_32 w = 0, h = 0;
  if (!png_read_header_guarded(r, w, h)) {
    // The size is known once libpng has checked the IHDR chunk, even when a later chunk is
    // broken or missing: the limit still applies (decoding will fail on the rest).
    w = png_get_image_width(r.png, r.info);
    h = png_get_image_height(r.png, r.info);
    if (w == 0 || h == 0) return not_readable(ImageFormat::kPng, r.message);
  }
  return ImageHeader{ImageFormat::kPng, w, h, 0};
}

// --- WebP: libwebp's WebPGetInfo reads the VP8/VP8L/VP8X header. ------------------------------

std::variant<ImageHeader, LoadError> webp_header(std::span<const uint8_t> bytes) {
  int w = 0, h = 0;
  if (!WebPGetInfo(bytes.data(), bytes.size(), &w, &h))
    return not_readable(ImageFormat::kWebp, "bad header");
  return ImageHeader{ImageFormat::kWebp, w, h, 0};
}

// --- TIFF: libtiff's first directory, the page OpenCV decodes. --------------------------------

struct TiffSource {
  std::span<const uint8_t> bytes;
  toff_t at = 0;
  char message[160] = {};
};

tsize_t tiff_read(thandle_t h, tdata_t out, tsize_t n) {
  auto* s = static_cast<TiffSource*>(h);
  if (s->at >= s->bytes.size() || n <= 0) return 0;
  const size_t count = std::min<size_t>(size_t(n), s->bytes.size() - size_t(s->at));
  std::memcpy(out, s->bytes.data() + s->at, count);
  s->at += count;
  return tsize_t(count);
}
tsize_t tiff_write(thandle_t, tdata_t, tsize_t) {
  return 0;
}
toff_t tiff_seek(thandle_t h, toff_t offset, int whence) {
  auto* s = static_cast<TiffSource*>(h);
  const toff_t base = whence == SEEK_CUR ? s->at : whence == SEEK_END ? s->bytes.size() : 0;
  s->at = base + offset;
  return s->at;
}
int tiff_close(thandle_t) {
  return 0;
}
toff_t tiff_size(thandle_t h) {
  return static_cast<TiffSource*>(h)->bytes.size();
}
int tiff_on_error(TIFF*, void* user, const char*, const char* format, va_list args) {
  auto* s = static_cast<TiffSource*>(user);
  if (!s->message[0]) std::vsnprintf(s->message, sizeof s->message, format, args);
  return 1;  // handled: nothing reaches stderr
}
int tiff_on_warning(TIFF*, void*, const char*, const char*, va_list) {
  return 1;
}

std::variant<ImageHeader, LoadError> tiff_header(std::span<const uint8_t> bytes) {
  TiffSource source{bytes};
  TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
  if (!options) return not_readable(ImageFormat::kTiff, "out of memory");
  TIFFOpenOptionsSetErrorHandlerExtR(options, tiff_on_error, &source);
  TIFFOpenOptionsSetWarningHandlerExtR(options, tiff_on_warning, &source);
  // Directory arrays (strip offsets, colour maps) are sized by the file: bound each one.
  TIFFOpenOptionsSetMaxSingleMemAlloc(options, 64 << 20);
  TIFF* tif = TIFFClientOpenExt("upload", "rm", &source, tiff_read, tiff_write, tiff_seek,
                                tiff_close, tiff_size, nullptr, nullptr, options);
  TIFFOpenOptionsFree(options);
  if (!tif)
    return not_readable(ImageFormat::kTiff, source.message[0] ? source.message : "bad header");
  uint32_t w = 0, h = 0;
  const bool ok = TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &w) == 1 &&
                  TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &h) == 1;
  TIFFClose(tif);
  if (!ok) return not_readable(ImageFormat::kTiff, "no image size");
  return ImageHeader{ImageFormat::kTiff, w, h, 0};
}

// --- BMP: the fixed header, read as OpenCV's BmpDecoder reads it. -----------------------------

std::variant<ImageHeader, LoadError> bmp_header(std::span<const uint8_t> b) {
  auto u16 = [&](size_t at) { return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8; };
  auto u32 = [&](size_t at) { return u16(at) | u16(at + 2) << 16; };
  if (b.size() < 26) return not_readable(ImageFormat::kBmp, "the file ends inside the header");
  const uint32_t info_size = u32(14);
  long long w = 0, h = 0;
  if (info_size >= 36 && b.size() >= 26) {
    w = int32_t(u32(18));
    h = int32_t(u32(22));
  } else if (info_size == 12) {
    w = u16(18);
    h = u16(20);
  } else {
    return not_readable(ImageFormat::kBmp, "unknown header");
  }
  // A negative height means rows stored top-down.
  return ImageHeader{ImageFormat::kBmp, w, h < 0 ? -h : h, 0};
}

std::variant<ImageHeader, LoadError> jpeg_header(std::span<const uint8_t> bytes) {
  auto header = read_jpeg_header(bytes);
  if (auto* e = std::get_if<LoadError>(&header)) return *e;
  const JpegHeader& j = std::get<JpegHeader>(header);
  return ImageHeader{ImageFormat::kJpeg, j.width, j.height, j.min_bytes};
}

std::string megapixels(double mp) {
  return std::to_string(int(mp + 0.5));
}

}  // namespace

std::variant<ImageHeader, LoadError> read_image_header(std::span<const uint8_t> bytes) {
  auto format = sniff_image_format(bytes);
  if (!format)
    return LoadError{LoadErrorKind::kNotAnImage,
                     "not a readable image (" + ImageFormatSet::all().describe() + " expected)"};
  switch (*format) {
    case ImageFormat::kJpeg:
      return jpeg_header(bytes);
    case ImageFormat::kPng:
      return png_header(bytes);
    case ImageFormat::kWebp:
      return webp_header(bytes);
    case ImageFormat::kTiff:
      return tiff_header(bytes);
    case ImageFormat::kBmp:
      return bmp_header(bytes);
  }
  return LoadError{LoadErrorKind::kNotAnImage, "not an image"};
}

std::variant<ImageHeader, LoadError> admit_image(std::span<const uint8_t> bytes,
                                                 const std::string& name,
                                                 const AdmissionPolicy& policy) {
  if (bytes.empty())
    return LoadError{LoadErrorKind::kEmpty,
                     name + ": the file is empty; give a " + policy.formats.describe() + " photo"};
  if (auto format = sniff_image_format(bytes); format && !policy.formats.contains(*format))
    return LoadError{LoadErrorKind::kNotAnImage, name + ": " + format_name(*format) +
                                                     " images are not accepted here (" +
                                                     policy.formats.describe() + " expected)"};
  auto header = read_image_header(bytes);
  if (auto* e = std::get_if<LoadError>(&header)) {
    LoadError error = *e;
    if (error.status == LoadErrorKind::kNotAnImage && !sniff_image_format(bytes))
      error.message = "not a readable image (" + policy.formats.describe() + " expected)";
    error.message = name + ": " + error.message;
    return error;
  }
  const ImageHeader& h = std::get<ImageHeader>(header);
  if (h.width <= 0 || h.height <= 0)
    return LoadError{LoadErrorKind::kNotAnImage, name + ": the image has no pixels (" +
                                                     std::to_string(h.width) + "x" +
                                                     std::to_string(h.height) + ")"};
  const double limit = h.format == ImageFormat::kJpeg
                           ? policy.max_megapixels_jpeg
                           : std::min(policy.max_megapixels_jpeg, policy.max_megapixels_other);
  if (double(h.width) * double(h.height) > limit * 1e6)
    return LoadError{LoadErrorKind::kTooLarge,
                     name + ": the image is " + std::to_string(h.width) + "x" +
                         std::to_string(h.height) + ", over the limit of " + megapixels(limit) +
                         " megapixels for " + format_name(h.format) + "; downscale it first"};
  // Decoding it would give a grey image of nearly every pixel: the cost of a large photo for
  // none of its content.
  if ((long long)bytes.size() < h.min_bytes)
    return LoadError{LoadErrorKind::kTruncated,
                     name + ": the " + format_name(h.format) + " file is truncated: its " +
                         std::to_string(bytes.size()) + " bytes cannot hold most of its " +
                         std::to_string(h.width) + "x" + std::to_string(h.height) +
                         " pixels; get the whole file"};
  return header;
}

}  // namespace camruler::io
