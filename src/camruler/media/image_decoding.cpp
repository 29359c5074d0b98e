#include "camruler/media/image_decoding.h"

#include "camruler/media/opencv_media_loader.h"

namespace camruler::media {

cv::Mat decode_image(std::span<const uint8_t> bytes, int flags) {
  const OpenCvMedia* media = opencv_media();
  return media && !bytes.empty() ? media->decode(bytes, flags) : cv::Mat();
}

cv::Mat read_image(const std::string& path, int flags) {
  const OpenCvMedia* media = opencv_media();
  return media ? media->read(path, flags) : cv::Mat();
}

}  // namespace camruler::media
