// SerializedDetector: calls from many threads reach the wrapped detector one at a time.
#include "camruler/detect/serialized_detector.h"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace camruler::detect {
namespace {

// Notices a second call arriving while one is inside: each call waits up to `window` for company
// (returning as soon as it comes), so two unserialised calls meet for certain.
class OverlapDetector final : public Detector {
 public:
  explicit OverlapDetector(std::chrono::milliseconds window) : window_(window) {}
  std::vector<Detection> detect(const cv::Mat&) override {
    std::unique_lock lock(mutex_);
    if (++inside_ > 1) overlapped_ = true;
    changed_.notify_all();
    changed_.wait_for(lock, window_, [&] { return overlapped_; });
    --inside_;
    ++calls_;
    return {Detection{cv::Rect2d(1, 2, 3, 4), 0, "thing", 0.5f}};
  }
  const std::vector<std::string>& class_names() const override { return names_; }
  bool overlapped() const { return overlapped_; }
  int calls() const { return calls_; }

 private:
  std::chrono::milliseconds window_;
  std::mutex mutex_;
  std::condition_variable changed_;
  int inside_ = 0;
  int calls_ = 0;
  bool overlapped_ = false;  // read after the threads have joined
  std::vector<std::string> names_{"thing"};
};

void call_from_threads(Detector& detector, int threads, int calls_each) {
  const cv::Mat image(8, 8, CV_8UC3, cv::Scalar::all(0));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (int i = 0; i < calls_each; ++i) {
        if (i % 2)
          detector.detect_batch({image, image});
        else
          detector.detect(image);
      }
    });
  for (auto& t : pool) t.join();
}

TEST(SerializedDetector, TheFakeSeesUnserialisedCallsMeet) {
  OverlapDetector raw(std::chrono::seconds(10));
  call_from_threads(raw, 2, 1);
  EXPECT_TRUE(raw.overlapped());
}

TEST(SerializedDetector, CallsFromManyThreadsNeverMeet) {
  OverlapDetector inner(std::chrono::milliseconds(5));
  SerializedDetector shared(inner);
  call_from_threads(shared, 4, 6);
  EXPECT_FALSE(inner.overlapped());
  EXPECT_EQ(inner.calls(), 4 * (3 + 3 * 2));
}

TEST(SerializedDetector, PassesResultsAndClassNamesThrough) {
  OverlapDetector inner(std::chrono::milliseconds(0));
  SerializedDetector shared(inner);
  const auto found = shared.detect(cv::Mat(4, 4, CV_8UC3));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].box_in_image, cv::Rect2d(1, 2, 3, 4));
  EXPECT_EQ(shared.class_names(), std::vector<std::string>{"thing"});
  EXPECT_EQ(shared.detect_batch({cv::Mat(4, 4, CV_8UC3), cv::Mat(4, 4, CV_8UC3)}).size(), 2u);
}

}  // namespace
}  // namespace camruler::detect
