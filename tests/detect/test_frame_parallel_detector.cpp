// Several frames in flight give exactly the detections of one detector, in submission order.
#include "camruler/detect/frame_parallel_detector.h"

#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <deque>
#include <filesystem>

namespace camruler::detect {
namespace {

const std::string kShared = CAMRULER_SHARED_DIR;

TEST(FrameParallelDetector, SameDetectionsInSubmissionOrder) {
  const std::string model = kShared + "/models/yolov8n-coco-opset12.onnx";
  if (!std::filesystem::exists(model) || !std::filesystem::exists(kShared + "/data/bus.jpg"))
    GTEST_SKIP() << "../shared/models and ../shared/data are absent: real-model test skipped";
  const cv::Mat bus = cv::imread(kShared + "/data/bus.jpg");
  cv::Mat flipped;
  cv::flip(bus, flipped, 1);
  YoloOptions o;
  o.model_path = model;
  o.input_size = 320;
  std::string error;
  auto single = YoloDetector::create(o, &error);
  ASSERT_TRUE(single) << error;
  const auto want_bus = single->detect(bus), want_flipped = single->detect(flipped);
  ASSERT_FALSE(want_bus.empty());

  auto pool = FrameParallelDetector::create(o, 2, &error);
  ASSERT_TRUE(pool) << error;
  EXPECT_EQ(pool->workers(), 2);
  EXPECT_EQ(pool->class_names().size(), 80u);
  std::deque<std::future<std::vector<Detection>>> pending;
  for (int i = 0; i < 6; ++i) pending.push_back(pool->submit(i % 2 ? flipped : bus));
  for (int i = 0; i < 6; ++i) {
    const auto got = pending[std::size_t(i)].get();
    const auto& want = i % 2 ? want_flipped : want_bus;
    ASSERT_EQ(got.size(), want.size()) << "frame " << i;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].class_id, want[k].class_id);
      EXPECT_NEAR(got[k].box_in_image.x, want[k].box_in_image.x, 1e-3);
      EXPECT_NEAR(got[k].score, want[k].score, 1e-5);
    }
  }
  pool.reset();
  cv::setNumThreads(-1);  // the pool set one thread for the process; the other tests want all
}

TEST(FrameParallelDetector, RefusesZeroWorkersAndBadModels) {
  std::string error;
  YoloOptions o;
  o.model_path = "/nonexistent/model.onnx";
  EXPECT_FALSE(FrameParallelDetector::create(o, 0, &error));
  EXPECT_NE(error.find("at least 1"), std::string::npos);
  EXPECT_FALSE(FrameParallelDetector::create(o, 2, &error));
  EXPECT_NE(error.find("cannot be opened"), std::string::npos);
  cv::setNumThreads(-1);
}

}  // namespace
}  // namespace camruler::detect
