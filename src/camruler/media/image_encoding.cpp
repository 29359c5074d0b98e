#include "camruler/media/image_encoding.h"

#include "camruler/media/jpeg_encoder.h"
#include "camruler/media/opencv_media_loader.h"
#include "camruler/media/png_encoder.h"

#include <algorithm>
#include <cctype>
#include <fstream>

namespace camruler::media {
namespace {

std::string lower_extension(const std::string& name) {
  const size_t dot = name.rfind('.');
  std::string ext = dot == std::string::npos ? name : name.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// The one parameter the direct encoders take, or nullopt when params ask for anything else
// (the plugin then writes the file as OpenCV would).
std::optional<int> only_param(const std::vector<int>& params, int id, int absent) {
  if (params.empty()) return absent;
  if (params.size() == 2 && params[0] == id) return params[1];
  return std::nullopt;
}

// What libjpeg or libpng writes here: the format and its one parameter (JPEG quality or PNG
// compression level).
struct DirectEncoding {
  bool jpeg = true;
  int param = 0;
};

std::optional<DirectEncoding> direct_encoding(const std::string& ext, const cv::Mat& image,
                                              const std::vector<int>& params) {
  const int channels = image.channels();
  if (image.empty() || image.depth() != CV_8U || (channels != 1 && channels != 3 && channels != 4))
    return std::nullopt;
  std::optional<int> param;
  const bool jpeg = ext == "jpg" || ext == "jpeg" || ext == "jpe";
  if (jpeg) param = only_param(params, cv::IMWRITE_JPEG_QUALITY, 95);
  if (ext == "png") param = only_param(params, cv::IMWRITE_PNG_COMPRESSION, -1);
  if (!param) return std::nullopt;
  return DirectEncoding{jpeg, *param};
}

std::optional<std::vector<uint8_t>> encode_directly(const DirectEncoding& how,
                                                    const cv::Mat& image) {
  return how.jpeg ? encode_jpeg(image, how.param) : encode_png(image, how.param);
}

bool write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return bool(file);
}

}  // namespace

bool encode_image(const std::string& extension, const cv::Mat& image, std::vector<uint8_t>& bytes,
                  const std::vector<int>& params) {
  const std::string ext = lower_extension(extension);
  if (const auto how = direct_encoding(ext, image, params)) {
    auto encoded = encode_directly(*how, image);
    if (!encoded) return false;
    bytes = std::move(*encoded);
    return true;
  }
  const OpenCvMedia* media = opencv_media();
  return media && media->encode("." + ext, image, bytes, params);
}

bool write_image(const std::string& path, const cv::Mat& image, const std::vector<int>& params) {
  const std::string ext = lower_extension(path);
  if (const auto how = direct_encoding(ext, image, params)) {
    const auto encoded = encode_directly(*how, image);
    return encoded && write_bytes(path, *encoded);
  }
  const OpenCvMedia* media = opencv_media();
  return media && media->write(path, image, params);
}

}  // namespace camruler::media
