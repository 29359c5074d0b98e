// The image formats camruler reads, recognised from their first bytes (a file's name or a
// client's Content-Type is a claim, the magic bytes are what the decoder will act on).
//
//   auto format = sniff_image_format(bytes);          // ImageFormat::kJpeg for "\xFF\xD8\xFF..."
//   ImageFormatSet::photo_formats().contains(*format)  // true: JPEG, PNG and WebP
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace camruler::io {

enum class ImageFormat { kJpeg, kPng, kWebp, kTiff, kBmp };

// A set of formats, e.g. what a server accepts.
class ImageFormatSet {
 public:
  static ImageFormatSet all();
  // What phones and cameras write: JPEG, PNG (screenshots, exports) and WebP. TIFF and BMP are
  // left out where inputs come from strangers: their decoders are rarely exercised and large.
  static ImageFormatSet photo_formats();

  ImageFormatSet with(ImageFormat format) const;
  bool contains(ImageFormat format) const { return (bits_ >> int(format)) & 1u; }
  // "JPEG, PNG or WebP": for error messages.
  std::string describe() const;

 private:
  unsigned bits_ = 0;
};

// nullopt for any other content, including a body too short to tell.
std::optional<ImageFormat> sniff_image_format(std::span<const uint8_t> bytes);

const char* format_name(ImageFormat format);                     // "JPEG"
std::optional<ImageFormat> parse_format(std::string_view name);  // the inverse of format_name
const char* mime_type(ImageFormat format);                       // "image/jpeg"

}  // namespace camruler::io
