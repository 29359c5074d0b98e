// YoloSegmenter on a small graph shaped like an Ultralytics YOLOv8-seg export (onnx_builder.h):
// loading, refusals, masks exactly where the graph puts them, and `camruler locate --seg-model`.
#include "camruler/detect/yolo_detector.h"
#include "camruler/detect/yolo_graph.h"
#include "camruler/detect/yolo_segmenter.h"
#include "camruler/synth/workplane_scene.h"
#include "cli_run.h"
#include "onnx_builder.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core/version.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace camruler::detect {
namespace {

using testing::fake_yolo_detect;
using testing::fake_yolo_segment;
using testing::FakeYoloSegmentSpec;

std::unique_ptr<YoloSegmenter> make(std::vector<uint8_t> bytes, int input_size,
                                    std::string* error) {
  YoloOptions o;
  o.model_bytes = std::move(bytes);
  o.input_size = input_size;
  return YoloSegmenter::create(o, error);
}

cv::Mat black(int width, int height, std::initializer_list<cv::Rect> white) {
  cv::Mat image(height, width, CV_8UC3, cv::Scalar::all(0));
  for (const cv::Rect& r : white) image(r).setTo(cv::Scalar::all(255));
  return image;
}

cv::Mat region(cv::Size size, const cv::Rect& r) {
  cv::Mat m = cv::Mat::zeros(size, CV_8U);
  m(r).setTo(255);
  return m;
}

// Bilinear upsampling of a 0/1 mask gives 0.625 next to an edge and 0.625^2 < 0.5 at a corner
// between two edges (an image border is no edge: the samples are clamped there), so at gain 1
// a mask is its region without those corner pixels; upsampled twice more, without the corner
// triangles dx + dy <= 2 (products of the two edges' ramps below 0.5).
cv::Mat without_corners(const cv::Mat& mask, const cv::Rect& r, int triangle = 1) {
  cv::Mat out = mask.clone();
  const int x[] = {r.x, r.x + r.width - 1}, y[] = {r.y, r.y + r.height - 1}, step[] = {1, -1};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      const bool border_x = x[i] == 0 || x[i] == mask.cols - 1;
      const bool border_y = y[j] == 0 || y[j] == mask.rows - 1;
      if (border_x || border_y) continue;
      for (int dx = 0; dx < triangle; ++dx)
        for (int dy = 0; dx + dy < triangle; ++dy)
          out.at<uint8_t>(y[j] + step[j] * dy, x[i] + step[i] * dx) = 0;
    }
  }
  return out;
}

// The fake is only worth testing with if stock OpenCV 4.6 fails on it as on the real exports.
TEST(FakeSegmentModel, FailsOnStockOpenCv46AsTheRealExportsDo) {
  if (CV_VERSION_MAJOR != 4 || CV_VERSION_MINOR != 6) {
    GTEST_SKIP() << "OpenCV " << CV_VERSION << " is not 4.6: its failures may differ";
  }
  for (int64_t opset : {12, 17}) {
    FakeYoloSegmentSpec spec;
    spec.opset = opset;
    const auto bytes = fake_yolo_segment(spec);
    bool ran = true;
    try {
      cv::dnn::Net net =
          cv::dnn::readNetFromONNX(reinterpret_cast<const char*>(bytes.data()), bytes.size());
      const int dims[] = {1, 3, spec.size, spec.size};
      net.setInput(cv::Mat(4, dims, CV_32F, cv::Scalar(0.5)));
      net.forward();
    } catch (const cv::Exception&) {
      ran = false;
    }
    EXPECT_FALSE(ran) << "opset " << opset;
  }
}

class SegmentCut : public ::testing::TestWithParam<int64_t> {};

TEST_P(SegmentCut, CutsTheDetectMaskAndPrototypeOutputs) {
  FakeYoloSegmentSpec spec;
  spec.opset = GetParam();
  std::string error;
  const auto prepared = prepare_yolo_segment_graph(fake_yolo_segment(spec), 0, 0, &error);
  ASSERT_TRUE(prepared) << error;
  EXPECT_EQ(prepared->num_classes, 2);
  EXPECT_EQ(prepared->num_masks, 2);
  EXPECT_EQ(prepared->info.reg_max, 2);
  EXPECT_EQ(prepared->info.head_outputs,
            (std::vector<std::string>{"/model.22/Concat_1_output_0", "/model.22/Concat_2_output_0",
                                      "/model.22/Concat_3_output_0"}));
  EXPECT_EQ(prepared->mask_coeff_outputs,
            (std::vector<std::string>{"/model.22/cv4.0/cv4.0.2/Conv_output_0",
                                      "/model.22/cv4.1/cv4.1.2/Conv_output_0",
                                      "/model.22/cv4.2/cv4.2.2/Conv_output_0"}));
  EXPECT_EQ(prepared->proto_output, "output1");
  auto segmenter = make(fake_yolo_segment(spec), 0, &error);
  ASSERT_TRUE(segmenter) << error;
  EXPECT_EQ(segmenter->info().route, YoloRoute::kHeadCut);
  EXPECT_EQ(segmenter->num_masks(), 2);
  EXPECT_EQ(segmenter->class_names(), (std::vector<std::string>{"top", "side"}));
  EXPECT_EQ(segmenter->input_size(), 128);
}

INSTANTIATE_TEST_SUITE_P(Opsets, SegmentCut, ::testing::Values(12, 13, 17));

TEST(YoloSegmenter, MaskIsTheWhitePartOfTheBoxNotTheBox) {
  std::string error;
  auto segmenter = make(fake_yolo_segment({}), 0, &error);
  ASSERT_TRUE(segmenter) << error;
  // A white 16 x 16 in the stride-32 cell (32, 64): a quarter white, class 0 with logit 0; a
  // white 8 x 8 continues it across the cell's right edge, too little for a detection there.
  const cv::Rect white(48, 72, 16, 16), beyond(64, 72, 8, 8);
  const auto found = segmenter->segment(black(128, 128, {white, beyond}));
  ASSERT_EQ(found.size(), 1u);
  const Detection& d = found[0].detection;
  EXPECT_EQ(d.class_name, "top");
  EXPECT_NEAR(d.score, 0.5f, 1e-4);
  EXPECT_NEAR(d.box_in_image.x, 32, 1e-3);
  EXPECT_NEAR(d.box_in_image.y, 64, 1e-3);
  EXPECT_NEAR(d.box_in_image.width, 32, 1e-3);
  // The mask is the white part inside the box: the crop removes `beyond`.
  const cv::Mat mask = full_mask(found[0].mask, {128, 128});
  EXPECT_EQ(found[0].mask.area(), white.area() - 4);
  EXPECT_EQ(cv::countNonZero(mask ^ without_corners(region({128, 128}, white), white)), 0);
  // detect() gives the same boxes without masks.
  const auto boxes = segmenter->detect(black(128, 128, {white, beyond}));
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_NEAR(boxes[0].box_in_image.x, d.box_in_image.x, 1e-6);
  EXPECT_EQ(segmenter->last_timings().images, 1);
}

TEST(YoloSegmenter, EachBoxTakesItsOwnAnchorsCoefficients) {
  std::string error;
  auto segmenter = make(fake_yolo_segment({}), 0, &error);
  ASSERT_TRUE(segmenter) << error;
  // Two cells, different white parts; a black cell's coefficients would give the inverse mask,
  // a finer level's too.
  const cv::Rect a(0, 0, 32, 8), b(96, 104, 16, 24);
  const auto found = segmenter->segment(black(128, 128, {a, b}));
  ASSERT_EQ(found.size(), 2u);
  // a keeps three corners on the image border, b two.
  const cv::Mat expected =
      without_corners(region({128, 128}, a), a) | without_corners(region({128, 128}, b), b);
  const cv::Mat got = full_mask(found[0].mask, {128, 128}) | full_mask(found[1].mask, {128, 128});
  EXPECT_EQ(cv::countNonZero(got ^ expected), 0);
  EXPECT_EQ(found[0].mask.area() + found[1].mask.area(), a.area() + b.area() - 3);
}

TEST(YoloSegmenter, MasksFollowTheLetterboxToTheImage) {
  std::string error;
  auto segmenter = make(fake_yolo_segment({}), 0, &error);
  ASSERT_TRUE(segmenter) << error;
  // 256 x 128 into 128 x 128: gain 0.5, 32 rows of padding on top. The white 32 x 32 is the
  // quarter (48, 64)-(64, 80) of the input cell (32, 64), whose box is (64, 64, 64, 64) here.
  const cv::Rect white(96, 64, 32, 32);
  auto found = segmenter->segment(black(256, 128, {white}));
  // The padding (gray 114) fires cells too; their boxes lie outside the image (height 0).
  std::erase_if(found,
                [](const SegmentedDetection& s) { return s.detection.box_in_image.height < 1; });
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].detection.box_in_image.x, 64, 1e-3);
  EXPECT_NEAR(found[0].detection.box_in_image.y, 64, 1e-3);
  EXPECT_NEAR(found[0].detection.box_in_image.width, 64, 1e-3);
  const cv::Mat mask = full_mask(found[0].mask, {256, 128});
  EXPECT_EQ(cv::countNonZero(mask ^ without_corners(region({256, 128}, white), white, 3)), 0);
}

TEST(YoloSegmenter, RunsAtAnotherInputSize) {
  std::string error;
  auto segmenter = make(fake_yolo_segment({}), 256, &error);
  ASSERT_TRUE(segmenter) << error;
  EXPECT_EQ(segmenter->input_size(), 256);
  // Doubled, the white 16 x 16 fills the stride-32 cell (96, 128) of the input.
  const cv::Rect white(48, 64, 16, 16);
  const auto found = segmenter->segment(black(128, 128, {white}));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].detection.box_in_image.x, 48, 1e-3);
  const cv::Mat mask = full_mask(found[0].mask, {128, 128});
  EXPECT_EQ(cv::countNonZero(mask ^ region({128, 128}, white)), 0);
}

TEST(YoloSegmenter, RunsARectangularInput) {
  // 128 x 64 frames at a 128 x 64 input: prototypes 32 x 16, the crop scaled per axis.
  YoloOptions o;
  o.model_bytes = fake_yolo_segment({});
  o.input_size = 128;
  o.input_height = 64;
  std::string error;
  auto segmenter = YoloSegmenter::create(o, &error);
  ASSERT_TRUE(segmenter) << error;
  EXPECT_EQ(segmenter->input_height(), 64);
  const cv::Rect white(48, 8, 16, 16);
  const auto found = segmenter->segment(black(128, 64, {white}));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].detection.box_in_image.x, 32, 1e-3);
  EXPECT_NEAR(found[0].detection.box_in_image.y, 0, 1e-3);
  const cv::Mat mask = full_mask(found[0].mask, {128, 64});
  EXPECT_EQ(cv::countNonZero(mask ^ without_corners(region({128, 64}, white), white)), 0);
}

TEST(YoloSegmenter, RefusesDetectModelsAndTheDetectorRefusesSegmentModels) {
  std::string error;
  EXPECT_FALSE(make(fake_yolo_detect({}), 0, &error));
  EXPECT_NE(error.find("'detect' model"), std::string::npos) << error;
  EXPECT_NE(error.find("segment models only"), std::string::npos) << error;
  testing::FakeYoloSpec bare;
  bare.with_metadata = false;
  EXPECT_FALSE(make(fake_yolo_detect(bare), 0, &error));
  EXPECT_NE(error.find("a YOLO segment export has two"), std::string::npos) << error;

  YoloOptions o;
  o.model_bytes = fake_yolo_segment({});
  EXPECT_FALSE(YoloDetector::create(o, &error));
  EXPECT_NE(error.find("'segment' model"), std::string::npos) << error;
  FakeYoloSegmentSpec unnamed;
  unnamed.with_metadata = false;
  o.model_bytes = fake_yolo_segment(unnamed);
  EXPECT_FALSE(YoloDetector::create(o, &error));
  EXPECT_NE(error.find("has 2 outputs"), std::string::npos) << error;
}

TEST(YoloSegmenter, RefusesBadFilesAndOptions) {
  std::string error;
  YoloOptions o;
  o.model_path = "/nonexistent/seg.onnx";
  EXPECT_FALSE(YoloSegmenter::create(o, &error));
  EXPECT_NE(error.find("cannot be opened"), std::string::npos) << error;
  const auto model = fake_yolo_segment({});
  EXPECT_FALSE(
      make(std::vector<uint8_t>(model.begin(), model.begin() + long(model.size() / 2)), 0, &error));
  EXPECT_TRUE(error.find("truncated") != std::string::npos ||
              error.find("not an ONNX model") != std::string::npos)
      << error;
  EXPECT_FALSE(make(model, 100, &error));
  EXPECT_NE(error.find("multiple"), std::string::npos) << error;
  o.model_bytes = model;
  o.iou_threshold = -1;
  EXPECT_FALSE(YoloSegmenter::create(o, &error));
  EXPECT_NE(error.find("between 0 and 1"), std::string::npos) << error;
}

void write_bytes(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// `camruler locate --seg-model` end to end with the seg-shaped test graph (its masks are not faces,
// so only the plumbing and the exit codes are checked), and the user mistakes.
TEST(LocateCli, SegModelRunsEndToEndAndMistakesGetACode) {
  namespace fs = std::filesystem;
  if (!fs::exists(CAMRULER_BINARY)) GTEST_SKIP() << "the camruler program is not built";
  const fs::path dir = fs::path(::testing::TempDir()) / "camruler_seg_model_cli";
  fs::create_directories(dir);
  const auto spec = synth::random_workplane_scene({}, 4);
  ASSERT_TRUE(cv::imwrite((dir / "empty.png").string(), synth::render_workplane(spec, false).bgr));
  ASSERT_TRUE(cv::imwrite((dir / "scene.png").string(), synth::render_workplane(spec, true).bgr));
  write_bytes(dir / "seg.onnx", fake_yolo_segment({}));
  write_bytes(dir / "det.onnx", fake_yolo_detect({}));
  const std::string d = dir.string() + "/";
  CliRun r = run_camruler("plane calibrate " + d + "empty.png --board 11x8 --square 25 -o " + d +
                          "plane.yaml");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string locate = "locate " + d + "scene.png --plane " + d + "plane.yaml ";
  r = run_camruler(locate + "--seg-model " + d + "seg.onnx --json " + d + "out.json");
  EXPECT_TRUE(r.code == 0 || r.code == 1) << r.output;
  std::ifstream json_file(d + "out.json");
  ASSERT_TRUE(json_file) << r.output;
  EXPECT_EQ(nlohmann::json::parse(json_file)["object_finder"], "segmentation-model");
  r = run_camruler(locate + "--seg-model " + d + "det.onnx");
  EXPECT_EQ(r.code, 6) << r.output;
  EXPECT_NE(r.output.find("segment models only"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  r = run_camruler(locate + "--model " + d + "det.onnx --seg-model " + d + "seg.onnx");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("not both"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace camruler::detect
