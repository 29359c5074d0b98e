#include "camruler/detect/letterbox.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler::detect {

Letterbox letterbox_for(cv::Size image_size, cv::Size input_size) {
  Letterbox lb;
  lb.image_size = image_size;
  lb.input_size = input_size;
  if (image_size.width <= 0 || image_size.height <= 0) return lb;
  lb.gain = std::min(double(input_size.height) / image_size.height,
                     double(input_size.width) / image_size.width);
  // Python's round() is round-half-even; std::nearbyint with the default rounding mode matches.
  lb.scaled_size = {int(std::nearbyint(image_size.width * lb.gain)),
                    int(std::nearbyint(image_size.height * lb.gain))};
  const double dw = (input_size.width - lb.scaled_size.width) / 2.0;
  const double dh = (input_size.height - lb.scaled_size.height) / 2.0;
  lb.left = int(std::nearbyint(dw - 0.1));
  lb.top = int(std::nearbyint(dh - 0.1));
  return lb;
}

cv::Mat letterbox_image(const cv::Mat& bgr, const Letterbox& lb) {
  cv::Mat scaled;
  if (bgr.size() != lb.scaled_size) {
    cv::resize(bgr, scaled, lb.scaled_size, 0, 0, cv::INTER_LINEAR);
  } else {
    scaled = bgr;
  }
  const int right = lb.input_size.width - lb.scaled_size.width - lb.left;
  const int bottom = lb.input_size.height - lb.scaled_size.height - lb.top;
  cv::Mat out;
  cv::copyMakeBorder(scaled, out, lb.top, bottom, lb.left, right, cv::BORDER_CONSTANT,
                     cv::Scalar(114, 114, 114));
  return out;
}

cv::Size rect_input_size(cv::Size frame_size, int long_side, int stride) {
  if (frame_size.width <= 0 || frame_size.height <= 0 || long_side <= 0 || stride <= 0) return {};
  const double gain = double(long_side) / std::max(frame_size.width, frame_size.height);
  auto up = [&](double v) {
    const int px = int(std::nearbyint(v * gain));
    return (px + stride - 1) / stride * stride;
  };
  return {up(frame_size.width), up(frame_size.height)};
}

cv::Rect2d image_from_input(const cv::Rect2d& box, const Letterbox& lb) {
  // Ultralytics recomputes the padding from the gain (scale_boxes), which equals left/top.
  const double pad_x =
      std::nearbyint((lb.input_size.width - lb.image_size.width * lb.gain) / 2 - 0.1);
  const double pad_y =
      std::nearbyint((lb.input_size.height - lb.image_size.height * lb.gain) / 2 - 0.1);
  const double w = lb.image_size.width, h = lb.image_size.height;
  const double x1 = std::clamp((box.x - pad_x) / lb.gain, 0.0, w);
  const double y1 = std::clamp((box.y - pad_y) / lb.gain, 0.0, h);
  const double x2 = std::clamp((box.x + box.width - pad_x) / lb.gain, 0.0, w);
  const double y2 = std::clamp((box.y + box.height - pad_y) / lb.gain, 0.0, h);
  return {x1, y1, x2 - x1, y2 - y1};
}

cv::Rect2d input_from_image(const cv::Rect2d& box, const Letterbox& lb) {
  const double pad_x =
      std::nearbyint((lb.input_size.width - lb.image_size.width * lb.gain) / 2 - 0.1);
  const double pad_y =
      std::nearbyint((lb.input_size.height - lb.image_size.height * lb.gain) / 2 - 0.1);
  return {box.x * lb.gain + pad_x, box.y * lb.gain + pad_y, box.width * lb.gain,
          box.height * lb.gain};
}

}  // namespace camruler::detect
