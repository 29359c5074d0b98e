// A detector that many threads may call: every call into the wrapped one runs under one lock, one
// at a time. OpenCV's DNN network is not safe to run from two threads at once, so a process that
// serves several requests (camruler serve: the measure and the locate endpoints, and their
// workers) wraps its one model once and hands this wrapper to everything that detects.
//
//   auto yolo = YoloDetector::create(options, &error);
//   SerializedDetector shared(*yolo);        // outlives the services that use it
//   measure_options.detector = &shared;  locate_options.detector = &shared;
#pragma once

#include "camruler/detect/detector.h"

#include <mutex>

namespace camruler::detect {

class SerializedDetector final : public Detector {
 public:
  explicit SerializedDetector(Detector& inner) : inner_(inner) {}  // not owned

  std::vector<Detection> detect(const cv::Mat& bgr) override;
  std::vector<std::vector<Detection>> detect_batch(const std::vector<cv::Mat>& images) override;
  // Fixed once the model is loaded: read without the lock.
  const std::vector<std::string>& class_names() const override { return inner_.class_names(); }

 private:
  Detector& inner_;
  std::mutex mutex_;
};

}  // namespace camruler::detect
