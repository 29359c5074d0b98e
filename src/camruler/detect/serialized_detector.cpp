#include "camruler/detect/serialized_detector.h"

namespace camruler::detect {

std::vector<Detection> SerializedDetector::detect(const cv::Mat& bgr) {
  std::lock_guard lock(mutex_);
  return inner_.detect(bgr);
}

std::vector<std::vector<Detection>> SerializedDetector::detect_batch(
    const std::vector<cv::Mat>& images) {
  std::lock_guard lock(mutex_);
  return inner_.detect_batch(images);
}

}  // namespace camruler::detect
