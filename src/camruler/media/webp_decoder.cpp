#include "camruler/media/webp_decoder.h"

#include <webp/decode.h>

namespace camruler::media {

cv::Mat decode_webp(std::span<const uint8_t> bytes) {
  int width = 0, height = 0;
  if (bytes.empty() || !WebPGetInfo(bytes.data(), bytes.size(), &width, &height) || width <= 0 ||
      height <= 0)
    return {};
  cv::Mat bgr(height, width, CV_8UC3);
  if (!WebPDecodeBGRInto(bytes.data(), bytes.size(), bgr.data, bgr.total() * bgr.elemSize(),
                         int(bgr.step)))
    return {};
  return bgr;
}

}  // namespace camruler::media
