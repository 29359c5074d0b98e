#include "camruler/io/image_loader.h"

#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <iterator>

namespace camruler::io {
namespace {

LoadError make_error(LoadErrorKind kind, const std::string& name, const std::string& what) {
  return {kind, name + ": " + what};
}

// Reads width and height from a PNG or JPEG header without decoding, so that an oversized image
// is refused before its pixels are allocated. Returns false when the format is not recognised.
bool peek_size(const std::vector<uint8_t>& b, long long& w, long long& h) {
  if (b.size() >= 24 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') {
    w = (long long)b[16] << 24 | b[17] << 16 | b[18] << 8 | b[19];
    h = (long long)b[20] << 24 | b[21] << 16 | b[22] << 8 | b[23];
    return true;
  }
  if (b.size() >= 4 && b[0] == 0xFF && b[1] == 0xD8) {
    size_t i = 2;
    while (i + 9 < b.size()) {
      if (b[i] != 0xFF) {
        ++i;
        continue;
      }
      const uint8_t marker = b[i + 1];
      const size_t len = size_t(b[i + 2]) << 8 | b[i + 3];
      const bool sof =
          (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC);
      if (sof) {
        h = b[i + 5] << 8 | b[i + 6];
        w = b[i + 7] << 8 | b[i + 8];
        return true;
      }
      i += 2 + len;
    }
  }
  return false;
}

bool jpeg_is_truncated(const std::vector<uint8_t>& b) {
  if (b.size() < 2 || b[0] != 0xFF || b[1] != 0xD8) return false;
  // A complete JPEG ends with the EOI marker (some writers pad a few bytes after it).
  const size_t tail = std::min<size_t>(b.size(), 64);
  for (size_t i = b.size() - tail; i + 1 < b.size(); ++i)
    if (b[i] == 0xFF && b[i + 1] == 0xD9) return false;
  return true;
}

}  // namespace

std::variant<cv::Mat, LoadError> decode_image(const std::vector<uint8_t>& bytes,
                                              const std::string& name, const LoadOptions& options) {
  if (bytes.empty())
    return make_error(LoadErrorKind::kEmpty, name, "the file is empty; give a JPEG or PNG photo");
  long long w = 0, h = 0;
  if (peek_size(bytes, w, h) && double(w) * double(h) > options.max_megapixels * 1e6) {
    return make_error(LoadErrorKind::kTooLarge, name,
                      "the image is " + std::to_string(w) + "x" + std::to_string(h) +
                          ", over the limit of " + std::to_string(int(options.max_megapixels)) +
                          " megapixels; downscale it first");
  }
  if (jpeg_is_truncated(bytes))
    return make_error(
        LoadErrorKind::kTruncated, name,
        "the JPEG file is truncated (incomplete download or copy); get the whole file");
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty())
    return make_error(LoadErrorKind::kNotAnImage, name,
                      "not a readable image (JPEG, PNG, TIFF, BMP or WebP expected)");
  if (double(image.cols) * image.rows > options.max_megapixels * 1e6)
    return make_error(LoadErrorKind::kTooLarge, name,
                      "the image is over the megapixel limit; downscale it first");
  return image;
}

std::variant<LoadedImage, LoadError> load_image_reduced(const std::string& path,
                                                        const LoadOptions& options) {
  std::ifstream file(path, std::ios::binary);
  if (!file)
    return make_error(LoadErrorKind::kNotFound, path, "cannot open the file; check the path");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)),
                             std::istreambuf_iterator<char>());
  return decode_image_reduced(bytes, path, options);
}

std::variant<LoadedImage, LoadError> decode_image_reduced(const std::vector<uint8_t>& bytes,
                                                          const std::string& path,
                                                          const LoadOptions& options) {
  long long w = 0, h = 0;
  const bool is_jpeg = bytes.size() > 2 && bytes[0] == 0xFF && bytes[1] == 0xD8;
  if (is_jpeg && options.reduce_above_megapixels > 0 && peek_size(bytes, w, h) &&
      double(w) * double(h) > options.reduce_above_megapixels * 1e6 &&
      double(w) * double(h) <= options.max_megapixels * 1e6 && !jpeg_is_truncated(bytes)) {
    cv::Mat image;
    try {
      image = cv::imdecode(bytes, cv::IMREAD_REDUCED_COLOR_2);
    } catch (const cv::Exception&) {
      image.release();
    }
    // EXIF rotation may swap the sides; the reduction is the same either way.
    if (!image.empty()) return LoadedImage{image, 2, cv::Size(image.cols * 2, image.rows * 2)};
  }
  auto full = decode_image(bytes, path, options);
  if (auto* e = std::get_if<LoadError>(&full)) return *e;
  cv::Mat image = std::get<cv::Mat>(full);
  return LoadedImage{image, 1, image.size()};
}

std::variant<cv::Mat, LoadError> load_image(const std::string& path, const LoadOptions& options) {
  std::ifstream file(path, std::ios::binary);
  if (!file)
    return make_error(LoadErrorKind::kNotFound, path, "cannot open the file; check the path");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)),
                             std::istreambuf_iterator<char>());
  return decode_image(bytes, path, options);
}

}  // namespace camruler::io
