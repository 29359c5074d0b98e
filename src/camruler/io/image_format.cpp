#include "camruler/io/image_format.h"

#include "camruler/core/enum_names.h"

#include <string_view>

namespace camruler::io {

ImageFormatSet ImageFormatSet::all() {
  return photo_formats().with(ImageFormat::kTiff).with(ImageFormat::kBmp);
}

ImageFormatSet ImageFormatSet::photo_formats() {
  return ImageFormatSet().with(ImageFormat::kJpeg).with(ImageFormat::kPng).with(ImageFormat::kWebp);
}

ImageFormatSet ImageFormatSet::with(ImageFormat format) const {
  ImageFormatSet set = *this;
  set.bits_ |= 1u << int(format);
  return set;
}

std::string ImageFormatSet::describe() const {
  std::string text;
  const ImageFormat order[] = {ImageFormat::kJpeg, ImageFormat::kPng, ImageFormat::kTiff,
                               ImageFormat::kBmp, ImageFormat::kWebp};
  int remaining = 0;
  for (ImageFormat f : order) remaining += contains(f);
  for (ImageFormat f : order) {
    if (!contains(f)) continue;
    text += format_name(f);
    --remaining;
    text += remaining > 1 ? ", " : remaining == 1 ? " or " : "";
  }
  return text;
}

std::optional<ImageFormat> sniff_image_format(std::span<const uint8_t> bytes) {
  const std::string_view b(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  auto starts = [&](std::string_view magic, size_t at = 0) {
    return b.size() >= at + magic.size() && b.substr(at, magic.size()) == magic;
  };
  if (starts("\xFF\xD8\xFF")) return ImageFormat::kJpeg;
  if (starts("\x89PNG\r\n\x1A\n")) return ImageFormat::kPng;
  if (starts(std::string_view("II*\0", 4)) || starts(std::string_view("MM\0*", 4)))
    return ImageFormat::kTiff;
  // The file header (14 bytes) and the size field of the info header that follows it.
  if (starts("BM") && b.size() >= 26) return ImageFormat::kBmp;
  if (starts("RIFF") && starts("WEBP", 8)) return ImageFormat::kWebp;
  return std::nullopt;
}

namespace {

struct FormatNames {
  const char* name;
  const char* mime;
};

// Indexed by ImageFormat.
constexpr FormatNames kNames[] = {{"JPEG", "image/jpeg"},
                                  {"PNG", "image/png"},
                                  {"WebP", "image/webp"},
                                  {"TIFF", "image/tiff"},
                                  {"BMP", "image/bmp"}};

}  // namespace

const char* format_name(ImageFormat format) {
  return kNames[int(format)].name;
}

std::optional<ImageFormat> parse_format(std::string_view name) {
  constexpr ImageFormat kAll[] = {ImageFormat::kJpeg, ImageFormat::kPng, ImageFormat::kWebp,
                                  ImageFormat::kTiff, ImageFormat::kBmp};
  return parse_by_name(name, kAll, format_name);
}

const char* mime_type(ImageFormat format) {
  return kNames[int(format)].mime;
}

}  // namespace camruler::io
