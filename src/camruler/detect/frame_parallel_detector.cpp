#include "camruler/detect/frame_parallel_detector.h"

#include <opencv2/core/utility.hpp>

#include <utility>

namespace camruler::detect {

// One detector and the task running on it; a new task waits for the previous one, so that a
// detector is never used by two threads at once.
struct FrameParallelDetector::Worker {
  std::unique_ptr<YoloDetector> detector;
  std::future<void> running;
};

std::unique_ptr<FrameParallelDetector> FrameParallelDetector::create(const YoloOptions& options,
                                                                     int workers,
                                                                     std::string* error) {
  if (workers < 1) {
    if (error) *error = "the number of detection workers must be at least 1";
    return nullptr;
  }
  YoloOptions single = options;
  single.threads = 1;  // process-wide; see the header
  std::unique_ptr<FrameParallelDetector> pool(new FrameParallelDetector());
  for (int i = 0; i < workers; ++i) {
    auto worker = std::make_unique<Worker>();
    worker->detector = YoloDetector::create(single, error);
    if (!worker->detector) return nullptr;
    pool->workers_.push_back(std::move(worker));
  }
  return pool;
}

FrameParallelDetector::~FrameParallelDetector() {
  for (auto& w : workers_)
    if (w->running.valid()) w->running.wait();
}

std::future<std::vector<Detection>> FrameParallelDetector::submit(const cv::Mat& bgr) {
  Worker& w = *workers_[next_];
  next_ = (next_ + 1) % workers_.size();
  if (w.running.valid()) w.running.wait();
  auto promise = std::make_shared<std::promise<std::vector<Detection>>>();
  std::future<std::vector<Detection>> result = promise->get_future();
  YoloDetector* detector = w.detector.get();
  w.running = std::async(std::launch::async, [detector, bgr, promise] {
    try {
      promise->set_value(detector->detect(bgr));
    } catch (...) {
      promise->set_exception(std::current_exception());
    }
  });
  return result;
}

int FrameParallelDetector::workers() const {
  return int(workers_.size());
}
const std::vector<std::string>& FrameParallelDetector::class_names() const {
  return workers_.front()->detector->class_names();
}

}  // namespace camruler::detect
