// Reading photos from files or memory with every check a user's mistake needs: missing, empty,
// truncated or non-image files and images too large to process get a reason, not a crash.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace camruler::io {

enum class LoadErrorKind { kNotFound, kEmpty, kNotAnImage, kTruncated, kTooLarge };

struct LoadError {
  LoadErrorKind kind;
  std::string message;  // one sentence: what was wrong and what to do
};

struct LoadOptions {
  double max_megapixels = 200.0;
  // JPEGs larger than this are decoded at half size by the JPEG decoder itself (DCT scaling,
  // about 3x faster than a full decode) and `LoadedImage::reduction` says so; 0: never.
  double reduce_above_megapixels = 0;
};

struct LoadedImage {
  cv::Mat bgr;
  int reduction = 1;  // original pixels per decoded pixel (1 or 2)
  cv::Size original_size;
};

// BGR CV_8UC3 image with EXIF orientation applied, or the reason it could not be read.
std::variant<cv::Mat, LoadError> load_image(const std::string& path,
                                            const LoadOptions& options = {});
std::variant<cv::Mat, LoadError> decode_image(const std::vector<uint8_t>& bytes,
                                              const std::string& name,
                                              const LoadOptions& options = {});

// As load_image, with the optional reduced decode of very large JPEGs.
std::variant<LoadedImage, LoadError> load_image_reduced(const std::string& path,
                                                        const LoadOptions& options);
std::variant<LoadedImage, LoadError> decode_image_reduced(const std::vector<uint8_t>& bytes,
                                                          const std::string& name,
                                                          const LoadOptions& options);

}  // namespace camruler::io
