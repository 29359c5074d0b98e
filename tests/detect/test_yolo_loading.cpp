// Every loading route and every refusal, on small ONNX graphs built here (no model files needed).
#include "camruler/detect/yolo_detector.h"
#include "camruler/detect/yolo_graph.h"
#include "onnx_builder.h"

#include <gtest/gtest.h>
#include <opencv2/core/version.hpp>
#include <opencv2/dnn.hpp>

#include <cmath>
#include <fstream>

namespace camruler::detect {
namespace {

using testing::fake_decoded_head;
using testing::fake_yolo_detect;
using testing::FakeYoloSpec;

std::unique_ptr<YoloDetector> make(std::vector<uint8_t> bytes, int input_size, std::string* error) {
  YoloOptions o;
  o.model_bytes = std::move(bytes);
  o.input_size = input_size;
  return YoloDetector::create(o, error);
}

// Black image with white cells (x, y, side) in pixels.
cv::Mat cells(int size, std::initializer_list<cv::Rect> white) {
  cv::Mat image(size, size, CV_8UC3, cv::Scalar::all(0));
  for (const cv::Rect& r : white) image(r).setTo(cv::Scalar::all(255));
  return image;
}

// The fakes are only worth testing with if stock OpenCV 4.6 fails on them as on the real exports:
// opset 12 imports but cannot run the broadcast Mul; opset 17 does not import (Split sizes as an
// input, then the DFL Reshape); the decoded head does not import before its Split is rewritten.
TEST(FakeModels, FailOnStockOpenCv46AsTheRealExportsDo) {
  if (CV_VERSION_MAJOR != 4 || CV_VERSION_MINOR != 6) {
    GTEST_SKIP() << "OpenCV " << CV_VERSION << " is not 4.6: its failures may differ";
  }
  auto runs_whole = [](const std::vector<uint8_t>& bytes, int size) {
    try {
      cv::dnn::Net net =
          cv::dnn::readNetFromONNX(reinterpret_cast<const char*>(bytes.data()), bytes.size());
      const int dims[] = {1, 3, size, size};
      net.setInput(cv::Mat(4, dims, CV_32F, cv::Scalar(0.5)));
      net.forward();
      return true;
    } catch (const cv::Exception&) {
      return false;
    }
  };
  FakeYoloSpec spec;
  EXPECT_FALSE(runs_whole(fake_yolo_detect(spec), spec.size));
  spec.opset = 17;
  EXPECT_FALSE(runs_whole(fake_yolo_detect(spec), spec.size));
  EXPECT_FALSE(runs_whole(fake_decoded_head(32), 32));
}

TEST(NamesLiteral, ParsesUltralyticsDicts) {
  EXPECT_EQ(parse_names_literal("{0: 'person', 1: \"it's\", 2: 'a\\'b'}"),
            (std::vector<std::string>{"person", "it's", "a'b"}));
  EXPECT_EQ(parse_names_literal("{}"), std::vector<std::string>{});
  EXPECT_EQ(parse_names_literal("{1: 'gap'}"), std::nullopt);
  EXPECT_EQ(parse_names_literal("['a', 'b']"), std::nullopt);
  EXPECT_EQ(parse_names_literal("{0: 'open"), std::nullopt);
}

// Found by the yolo_graph fuzz harness: an id too long for an int threw out of the parser.
TEST(NamesLiteral, AnIdTooLongForAClassIndexIsRefusedNotThrown) {
  EXPECT_EQ(parse_names_literal("{0: 'persz'44444444444444444P%}"), std::nullopt);
  EXPECT_EQ(parse_names_literal("{99999999999999999999: 'x'}"), std::nullopt);
}

class HeadCut : public ::testing::TestWithParam<int64_t> {};

TEST_P(HeadCut, LoadsBothSplitFormsAndDecodesInCpp) {
  FakeYoloSpec spec;
  spec.opset = GetParam();
  std::string error;
  auto detector = make(fake_yolo_detect(spec), 0, &error);
  ASSERT_TRUE(detector) << error;
  const YoloModelInfo& info = detector->info();
  EXPECT_EQ(info.route, YoloRoute::kHeadCut);
  EXPECT_EQ(info.opset, spec.opset);
  EXPECT_EQ(info.reg_max, 2);
  EXPECT_EQ(info.names, (std::vector<std::string>{"sheet", "it's"}));
  EXPECT_EQ(info.head_outputs,
            (std::vector<std::string>{"/model.22/Concat_0_output_0", "/model.22/Concat_1_output_0",
                                      "/model.22/Concat_2_output_0"}));
  EXPECT_EQ(detector->input_size(), 128);
  EXPECT_LT(info.nodes_kept, info.nodes_total);
  // One white stride-32 cell: exactly that cell, class 0, score sigmoid(20 - 15).
  const auto found = detector->detect(cells(128, {cv::Rect(32, 64, 32, 32)}));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].class_id, 0);
  EXPECT_EQ(found[0].class_name, "sheet");
  EXPECT_NEAR(found[0].score, 1 / (1 + std::exp(-5.0)), 1e-4);
  EXPECT_NEAR(found[0].box_in_image.x, 32, 1e-3);
  EXPECT_NEAR(found[0].box_in_image.y, 64, 1e-3);
  EXPECT_NEAR(found[0].box_in_image.width, 32, 1e-3);
  EXPECT_NEAR(found[0].box_in_image.height, 32, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Opsets, HeadCut, ::testing::Values(12, 13, 17));

TEST(HeadCutSizes, RunsAtOtherMultiplesOf32) {
  std::string error;
  const auto bytes = fake_yolo_detect({});
  // At 256 a 128 x 128 image doubles: its white 32-cell covers four network cells of 32 (each
  // 16 image px); cells 0..31 of the image are never white, so x = 0 has no box.
  auto big = make(bytes, 256, &error);
  ASSERT_TRUE(big) << error;
  EXPECT_EQ(big->input_size(), 256);
  const auto found = big->detect(cells(128, {cv::Rect(32, 64, 32, 32)}));
  ASSERT_EQ(found.size(), 4u);
  for (const Detection& d : found) {
    EXPECT_NEAR(d.box_in_image.width, 16, 1e-3);
    EXPECT_GE(d.box_in_image.x, 32 - 1e-3);
    EXPECT_LE(d.box_in_image.x + d.box_in_image.width, 64 + 1e-3);
    EXPECT_GE(d.box_in_image.y, 64 - 1e-3);
    EXPECT_LE(d.box_in_image.y + d.box_in_image.height, 96 + 1e-3);
    EXPECT_GT(d.score, 0.9f);
  }
  // At 64 the image is letterboxed to 64 x 64 (gain 0.5): a 64-px white square becomes one cell.
  auto small = make(bytes, 64, &error);
  ASSERT_TRUE(small) << error;
  const auto one = small->detect(cells(128, {cv::Rect(64, 0, 64, 64)}));
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(one[0].box_in_image.x, 64, 1e-3);
  EXPECT_NEAR(one[0].box_in_image.width, 64, 1e-3);
}

TEST(HeadCutSizes, RefusesSizesThatAreNotMultiplesOfTheStride) {
  std::string error;
  EXPECT_FALSE(make(fake_yolo_detect({}), 100, &error));
  EXPECT_NE(error.find("multiple"), std::string::npos) << error;
}

TEST(HeadCut, BatchGivesTheSameAsOneByOne) {
  YoloOptions o;
  o.model_bytes = fake_yolo_detect({});
  o.max_batch = 3;
  std::string error;
  auto detector = YoloDetector::create(o, &error);
  ASSERT_TRUE(detector) << error;
  const std::vector<cv::Mat> images = {
      cells(128, {cv::Rect(0, 0, 32, 32)}), cells(96, {}),
      cells(128, {cv::Rect(96, 96, 32, 32), cv::Rect(0, 96, 32, 32)}), cv::Mat()};
  const auto batched = detector->detect_batch(images);
  ASSERT_EQ(batched.size(), 4u);
  EXPECT_EQ(batched[0].size(), 1u);
  EXPECT_EQ(batched[1].size(), 0u);
  EXPECT_EQ(batched[2].size(), 2u);
  EXPECT_EQ(batched[3].size(), 0u);
  for (std::size_t i = 0; i < images.size(); ++i) {
    const auto single = images[i].empty() ? std::vector<Detection>{} : detector->detect(images[i]);
    ASSERT_EQ(single.size(), batched[i].size());
    for (std::size_t k = 0; k < single.size(); ++k) {
      EXPECT_NEAR(single[k].box_in_image.x, batched[i][k].box_in_image.x, 1e-4);
      EXPECT_NEAR(single[k].score, batched[i][k].score, 1e-5);
    }
  }
}

TEST(HeadCut, PerClassGateAndThresholds) {
  YoloOptions o;
  o.model_bytes = fake_yolo_detect({});
  o.class_conf = {{"sheet", 0.999f}, {"not a class", 0.1f}};
  std::string error;
  auto detector = YoloDetector::create(o, &error);
  ASSERT_TRUE(detector) << error;
  EXPECT_TRUE(detector->detect(cells(128, {cv::Rect(32, 64, 32, 32)})).empty());  // 0.993 < gate
  o.class_conf = {{"sheet", 0.99f}};
  detector = YoloDetector::create(o, &error);
  ASSERT_TRUE(detector) << error;
  EXPECT_EQ(detector->detect(cells(128, {cv::Rect(32, 64, 32, 32)})).size(), 1u);
  o.conf_threshold = 1.5f;
  EXPECT_FALSE(YoloDetector::create(o, &error));
  EXPECT_NE(error.find("between 0 and 1"), std::string::npos) << error;
}

TEST(WholeGraph, RunsADecodedHeadAfterRewritingAnUnequalSplit) {
  std::string error;
  auto detector = make(fake_decoded_head(32), 0, &error);
  ASSERT_TRUE(detector) << error;
  EXPECT_EQ(detector->info().route, YoloRoute::kWholeGraph);
  EXPECT_EQ(detector->class_names(), (std::vector<std::string>{"dot", "none"}));
  const auto found = detector->detect(cells(32, {cv::Rect(5, 7, 1, 1)}));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].class_name, "dot");
  EXPECT_NEAR(found[0].score, 1.0f, 1e-5);
  EXPECT_NEAR(found[0].box_in_image.x, 5, 1e-4);
  EXPECT_NEAR(found[0].box_in_image.y, 7, 1e-4);
  EXPECT_NEAR(found[0].box_in_image.width, 1, 1e-4);
}

TEST(WholeGraph, RefusesAnotherInputSize) {
  std::string error;
  EXPECT_FALSE(make(fake_decoded_head(32), 64, &error));
  EXPECT_NE(error.find("fixed at 32x32"), std::string::npos) << error;
}

TEST(Refusals, NonDetectTasks) {
  for (const std::string task : {"segment", "pose", "obb", "classify"}) {
    FakeYoloSpec spec;
    spec.task = task;
    std::string error;
    EXPECT_FALSE(make(fake_yolo_detect(spec), 0, &error));
    EXPECT_NE(error.find("'" + task + "' model"), std::string::npos) << error;
    EXPECT_NE(error.find("detect models only"), std::string::npos) << error;
  }
}

TEST(Refusals, OtherArchitectures) {
  // A YOLOv5-style output [1, anchors, 5 + nc] with no per-scale head.
  testing::OnnxBuilder b(12);
  b.input("images", {1, 3, 32, 32});
  b.ints("shape", {1, 1024, 3});
  b.node("Reshape", {"images", "shape"}, {"output0"});
  b.output("output0", {1, 1024, 3});
  std::string error;
  EXPECT_FALSE(make(b.bytes(), 0, &error));
  EXPECT_NE(error.find("not a YOLOv8/YOLO11 detect export"), std::string::npos) << error;
}

TEST(Refusals, WithoutMetadataNamesAreMadeUp) {
  FakeYoloSpec spec;
  spec.with_metadata = false;
  std::string error;
  auto detector = make(fake_yolo_detect(spec), 0, &error);
  ASSERT_TRUE(detector) << error;
  EXPECT_EQ(detector->class_names(), (std::vector<std::string>{"class0", "class1"}));
}

TEST(Refusals, CorruptTruncatedAndNonOnnxFiles) {
  std::string error;
  const std::vector<uint8_t> model = fake_yolo_detect({});
  for (std::size_t keep : {model.size() / 2, model.size() - 7, std::size_t(40)}) {
    EXPECT_FALSE(make(std::vector<uint8_t>(model.begin(), model.begin() + long(keep)), 0, &error));
    EXPECT_TRUE(error.find("truncated") != std::string::npos ||
                error.find("not an ONNX model") != std::string::npos)
        << keep << ": " << error;
  }
  const std::string text = "this is a text file, not a model\n";
  EXPECT_FALSE(make(std::vector<uint8_t>(text.begin(), text.end()), 0, &error));
  EXPECT_NE(error.find("not an ONNX model"), std::string::npos) << error;
  const std::vector<uint8_t> jpeg_header = {0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x10, 'J', 'F', 'I', 'F'};
  EXPECT_FALSE(make(jpeg_header, 0, &error));
  EXPECT_NE(error.find("not an ONNX model"), std::string::npos) << error;
  std::vector<uint8_t> flipped = model;
  for (std::size_t i = 100; i < flipped.size(); i += 97) flipped[i] ^= 0x5A;
  EXPECT_FALSE(make(flipped, 0, &error));
  EXPECT_FALSE(error.empty());
}

TEST(Refusals, MissingAndEmptyFiles) {
  YoloOptions o;
  o.model_path = "/nonexistent/model.onnx";
  std::string error;
  EXPECT_FALSE(YoloDetector::create(o, &error));
  EXPECT_NE(error.find("cannot be opened"), std::string::npos) << error;
  const std::string empty = ::testing::TempDir() + "camruler_empty.onnx";
  std::ofstream(empty).close();
  o.model_path = empty;
  EXPECT_FALSE(YoloDetector::create(o, &error));
  EXPECT_NE(error.find("empty"), std::string::npos) << error;
}

TEST(Inspect, DescribesWithoutLoading) {
  YoloOptions o;
  o.model_bytes = fake_yolo_detect({});
  o.input_size = 320;
  std::string error;
  const auto info = YoloDetector::inspect(o, &error);
  ASSERT_TRUE(info) << error;
  EXPECT_EQ(info->task, "detect");
  EXPECT_EQ(info->model_input_width, 128);
  EXPECT_EQ(info->input_size, 320);
  EXPECT_EQ(info->max_stride, 32);
  const auto bytes = YoloDetector::rewritten_model(o, &error);
  ASSERT_TRUE(bytes) << error;
  EXPECT_LT(bytes->size(), o.model_bytes.size());
}

}  // namespace
}  // namespace camruler::detect
