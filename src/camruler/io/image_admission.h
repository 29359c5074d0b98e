// Admission of an image before any pixel is allocated: its format from the magic bytes, its size
// read by the same library that will decode it (libjpeg, libpng, libwebp, libtiff; BMP's fixed
// header as OpenCV reads it), and a refusal when the size is over the limit or the format is not
// accepted. A header that lies to a lenient parser (a fill byte before the frame marker, a second
// directory) cannot slip past, because no second parser is involved.
//
//   AdmissionPolicy policy;                        // every format, 200 MP JPEG / 100 MP others
//   auto header = admit_image(bytes, "photo.jpg", policy);
//   if (auto* e = std::get_if<LoadError>(&header)) return *e;   // kTooLarge, kNotAnImage, ...
#pragma once

#include "camruler/io/image_format.h"
#include "camruler/io/load_error.h"

#include <cstdint>
#include <span>
#include <string>
#include <variant>

namespace camruler::io {

struct ImageHeader {
  ImageFormat format = ImageFormat::kJpeg;
  long long width = 0;  // as stored, before any EXIF orientation
  long long height = 0;
  // The smallest file that can hold every pixel of this header (JPEG's Huffman coding spends at
  // least one bit per 8x8 block); 0 where the format has no such floor.
  long long min_bytes = 0;
};

struct AdmissionPolicy {
  ImageFormatSet formats = ImageFormatSet::all();
  // JPEGs can be decoded at half size by the DCT, so a phone's 200 MP photo costs a quarter of
  // its pixels; the other formats are decoded at full size only, every pixel held at once
  // (3 bytes each: 300 MB at 100 MP), hence their lower limit.
  double max_megapixels_jpeg = 200.0;
  double max_megapixels_other = 100.0;
};

// The size as the decoder will see it, or why the bytes are no image of a known format.
// Messages have no file name.
std::variant<ImageHeader, LoadError> read_image_header(std::span<const uint8_t> bytes);

// read_image_header, then the policy. Messages start with `name: `.
std::variant<ImageHeader, LoadError> admit_image(std::span<const uint8_t> bytes,
                                                 const std::string& name,
                                                 const AdmissionPolicy& policy);

}  // namespace camruler::io
