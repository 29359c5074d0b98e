// Detections drawn on a copy of a photo for `camruler detect --annotate`: each box with its class
// and score, in a colour per class, lines thick enough to see on a 12 MP photo.
#pragma once

#include "camruler/detect/detector.h"

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::detect {

cv::Mat draw_detections(const cv::Mat& bgr, const std::vector<Detection>& detections);

}  // namespace camruler::detect
