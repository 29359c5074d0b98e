// The one interface every object detector implements (YOLO ONNX models, supplied boxes, ...),
// shared by measurement, stereo and work-plane localization.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace camruler::detect {

struct Detection {
  cv::Rect2d box_in_image;  // x, y, width, height in original image pixels
  int class_id = 0;
  std::string class_name;
  float score = 0;  // confidence in [0, 1]
};

class Detector {
 public:
  virtual ~Detector() = default;
  // Detections in one BGR image (CV_8UC3), in original image pixels.
  virtual std::vector<Detection> detect(const cv::Mat& bgr) = 0;
  // Several images; implementations batch them in one forward pass where that is faster.
  virtual std::vector<std::vector<Detection>> detect_batch(const std::vector<cv::Mat>& images) {
    std::vector<std::vector<Detection>> out;
    out.reserve(images.size());
    for (const cv::Mat& image : images) out.push_back(detect(image));
    return out;
  }
  virtual const std::vector<std::string>& class_names() const = 0;
};

}  // namespace camruler::detect
