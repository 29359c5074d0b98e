// Detection on several frames at once, one frame per core: N detectors, each running its network
// single-threaded on its own thread; results come back through futures, which the caller waits
// for in frame order. OpenCV's layers scale poorly over cores (on the 2-core development machine a
// YOLOv8n forward pass at 480 took 93 ms on one thread and 75 ms on two), so one single-threaded
// network per core gives more frames per second, for one frame more latency.
//
//   auto pool = FrameParallelDetector::create(yolo_options, 2, &error);
//   auto pending = pool->submit(frame_n);      // returns at once
//   ... submit(frame_n_plus_1), track/measure the previous frame ...
//   std::vector<Detection> found = pending.get();
//
// Creating one sets OpenCV's thread count to 1 for the whole process (cv::setNumThreads is
// process-wide): the parallelism is across frames, not inside one.
#pragma once

#include "camruler/detect/yolo_detector.h"

#include <future>
#include <memory>
#include <string>
#include <vector>

namespace camruler::detect {

class FrameParallelDetector {
 public:
  // `workers` >= 1 detectors made from the same options, or nullptr with *error set.
  static std::unique_ptr<FrameParallelDetector> create(const YoloOptions& options, int workers,
                                                       std::string* error);
  ~FrameParallelDetector();
  FrameParallelDetector(const FrameParallelDetector&) = delete;
  FrameParallelDetector& operator=(const FrameParallelDetector&) = delete;

  // Starts detection on `bgr` (shared, not copied: keep its pixels unchanged until the future is
  // ready) on the next detector in turn; waits only when that detector is still busy.
  std::future<std::vector<Detection>> submit(const cv::Mat& bgr);

  int workers() const;
  const std::vector<std::string>& class_names() const;

 private:
  struct Worker;
  FrameParallelDetector() = default;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::size_t next_ = 0;
};

}  // namespace camruler::detect
