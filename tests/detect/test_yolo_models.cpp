// The real YOLOv8n exports in ../shared/models (skipped when ../shared is absent): both shapes of
// export load on this OpenCV and reproduce the recorded detections on bus.jpg.
#include "camruler/detect/yolo_detector.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>

namespace camruler::detect {
namespace {

const std::string kShared = CAMRULER_SHARED_DIR;

std::string model_path(const std::string& opset) {
  return kShared + "/models/yolov8n-coco-opset" + opset + ".onnx";
}

class RealModel : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(model_path(GetParam())) ||
        !std::filesystem::exists(kShared + "/data/bus.jpg")) {
      GTEST_SKIP() << "../shared/models and ../shared/data are absent: real-model tests skipped";
    }
  }
  std::unique_ptr<YoloDetector> make(int input_size) {
    YoloOptions o;
    o.model_path = model_path(GetParam());
    o.input_size = input_size;
    std::string error;
    auto detector = YoloDetector::create(o, &error);
    EXPECT_TRUE(detector) << error;
    return detector;
  }
};

TEST_P(RealModel, ReadsTheUltralyticsMetadata) {
  auto detector = make(0);
  ASSERT_TRUE(detector);
  const YoloModelInfo& info = detector->info();
  EXPECT_EQ(info.task, "detect");
  EXPECT_EQ(info.route, YoloRoute::kHeadCut);
  EXPECT_EQ(info.opset, std::stoi(GetParam()));
  ASSERT_EQ(info.names.size(), 80u);
  EXPECT_EQ(info.names[0], "person");
  EXPECT_EQ(info.names[79], "toothbrush");
  EXPECT_EQ(info.reg_max, 16);
  EXPECT_EQ(info.model_input_width, 640);
  EXPECT_EQ(detector->input_size(), 640);
  EXPECT_EQ(info.head_outputs,
            (std::vector<std::string>{"/model.22/Concat_output_0", "/model.22/Concat_1_output_0",
                                      "/model.22/Concat_2_output_0"}));
}

TEST_P(RealModel, BusMatchesTheRecordedDetectionsAt640) {
  std::ifstream in(kShared + "/data/bus.expected.json");
  const nlohmann::json expected = nlohmann::json::parse(in);
  auto detector = make(expected["input"].get<int>());
  ASSERT_TRUE(detector);
  const cv::Mat bus = cv::imread(kShared + "/data/bus.jpg");
  ASSERT_EQ(bus.cols, expected["image_size_wh"][0].get<int>());
  const auto found = detector->detect(bus);
  const auto& want = expected["detections"];
  ASSERT_EQ(found.size(), want.size());
  // Same order (by score), same classes, scores within 0.02, corners within 2 px.
  for (std::size_t i = 0; i < found.size(); ++i) {
    SCOPED_TRACE("detection " + std::to_string(i));
    EXPECT_EQ(found[i].class_name, want[i]["class"].get<std::string>());
    EXPECT_NEAR(found[i].score, want[i]["score"].get<double>(), 0.02);
    const cv::Rect2d& b = found[i].box_in_image;
    const auto& xyxy = want[i]["xyxy"];
    EXPECT_NEAR(b.x, xyxy[0].get<double>(), 2.0);
    EXPECT_NEAR(b.y, xyxy[1].get<double>(), 2.0);
    EXPECT_NEAR(b.x + b.width, xyxy[2].get<double>(), 2.0);
    EXPECT_NEAR(b.y + b.height, xyxy[3].get<double>(), 2.0);
  }
}

TEST_P(RealModel, RunsAt480And320) {
  const cv::Mat bus = cv::imread(kShared + "/data/bus.jpg");
  for (int size : {480, 320}) {
    SCOPED_TRACE(size);
    auto detector = make(size);
    ASSERT_TRUE(detector);
    EXPECT_EQ(detector->input_size(), size);
    const auto found = detector->detect(bus);
    int persons = 0, buses = 0;
    for (const auto& d : found) {
      persons += d.class_name == "person" && d.score > 0.5f;
      buses += d.class_name == "bus" && d.score > 0.5f;
    }
    EXPECT_EQ(buses, 1);
    EXPECT_EQ(persons, 3);  // the three standing in front of the bus
  }
}

TEST_P(RealModel, RectangularInputFindsWhatTheSquareOneFinds) {
  const cv::Mat bus = cv::imread(kShared + "/data/bus.jpg");  // 810x1080, portrait
  YoloOptions o;
  o.model_path = model_path(GetParam());
  o.input_size = 384;
  o.input_height = 480;
  std::string error;
  auto rect = YoloDetector::create(o, &error);
  ASSERT_TRUE(rect) << error;
  EXPECT_EQ(rect->input_size(), 384);
  EXPECT_EQ(rect->input_height(), 480);
  auto square = make(480);
  ASSERT_TRUE(square);
  const auto a = rect->detect(bus);
  const auto b = square->detect(bus);
  int matched = 0, confident = 0;
  for (const auto& d : b) {
    if (d.score < 0.5f) continue;
    ++confident;
    for (const auto& e : a) {
      const double iou =
          (d.box_in_image & e.box_in_image).area() / (d.box_in_image | e.box_in_image).area();
      if (e.class_id == d.class_id && iou > 0.9) {
        ++matched;
        break;
      }
    }
  }
  EXPECT_GE(confident, 4);
  EXPECT_EQ(matched, confident);
}

TEST_P(RealModel, BatchEqualsOneByOne) {
  YoloOptions o;
  o.model_path = model_path(GetParam());
  o.input_size = 320;
  o.max_batch = 2;
  std::string error;
  auto detector = YoloDetector::create(o, &error);
  ASSERT_TRUE(detector) << error;
  const cv::Mat bus = cv::imread(kShared + "/data/bus.jpg");
  cv::Mat flipped;
  cv::flip(bus, flipped, 1);
  const auto batched = detector->detect_batch({bus, flipped});
  ASSERT_EQ(batched.size(), 2u);
  const auto single = detector->detect(flipped);
  ASSERT_EQ(batched[1].size(), single.size());
  for (std::size_t i = 0; i < single.size(); ++i) {
    EXPECT_NEAR(batched[1][i].box_in_image.x, single[i].box_in_image.x, 0.05);
    EXPECT_NEAR(batched[1][i].score, single[i].score, 1e-4);
  }
}

INSTANTIATE_TEST_SUITE_P(Exports, RealModel, ::testing::Values("12", "17"));

}  // namespace
}  // namespace camruler::detect
