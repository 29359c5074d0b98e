// Reading photos from files or memory with every check a user's mistake needs: missing, empty,
// truncated or non-image files and images too large to process get a reason, not a crash.
// Every path goes through admit_image (image_admission.h) first, so no pixel is allocated for an
// image over the limit; JPEGs are then decoded by libjpeg directly (jpeg_decoder.h), PNG and WebP
// by libpng and libwebp (media/png_decoder.h, webp_decoder.h), TIFF and BMP by OpenCV.
#pragma once

#include "camruler/io/image_format.h"
#include "camruler/io/load_error.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace camruler::io {

struct LoadOptions {
  double max_megapixels = 200.0;
  // PNG, WebP, TIFF and BMP have no reduced decode: every pixel is held at once, so they get the
  // lower of the two limits.
  double max_megapixels_other_formats = 100.0;
  ImageFormatSet formats = ImageFormatSet::all();
  // JPEGs larger than this are decoded at half size by the JPEG decoder itself (DCT scaling,
  // about 3x faster than a full decode) and `LoadedImage::reduction` says so; 0: never.
  double reduce_above_megapixels = 0;
};

struct LoadedImage {
  cv::Mat bgr;
  int reduction = 1;  // original pixels per decoded pixel (1 or 2)
  cv::Size original_size;
  // The file ended early (an incomplete download or copy): what it held is decoded, the rest
  // is grey, and truncation_note says which part, for the user ("the file is truncated: ...").
  bool truncated = false;
  std::string truncation_note;
};

// BGR CV_8UC3 image with EXIF orientation applied, or the reason it could not be read. A
// truncated JPEG decodes (its missing part grey); these two drop the note.
std::variant<cv::Mat, LoadError> load_image(const std::string& path,
                                            const LoadOptions& options = {});
std::variant<cv::Mat, LoadError> decode_image(const std::vector<uint8_t>& bytes,
                                              const std::string& name,
                                              const LoadOptions& options = {});

// As load_image and decode_image, with the optional reduced decode of very large JPEGs and what
// is known about truncation.
std::variant<LoadedImage, LoadError> load_image_reduced(const std::string& path,
                                                        const LoadOptions& options);
std::variant<LoadedImage, LoadError> decode_image_reduced(const std::vector<uint8_t>& bytes,
                                                          const std::string& name,
                                                          const LoadOptions& options);

}  // namespace camruler::io
