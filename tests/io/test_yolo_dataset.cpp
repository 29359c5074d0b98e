// YOLO-format labels and dataset folders (io/yolo_dataset.h) and the detection JSON of
// `camruler detect` and `camruler eval detect` (io/detection_json.h).
#include "camruler/io/detection_json.h"
#include "camruler/io/yolo_dataset.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace camruler::io {
namespace {

using Labels = std::vector<YoloLabel>;

TEST(YoloLabels, BoxesAndPolygonsInImagePixels) {
  auto parsed =
      parse_yolo_labels("0 0.5 0.5 0.2 0.4\n\n1 0.1 0.2 0.3 0.2 0.3 0.6\n", {200, 100}, "a.txt");
  ASSERT_TRUE(std::holds_alternative<Labels>(parsed)) << std::get<std::string>(parsed);
  const Labels& labels = std::get<Labels>(parsed);
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_EQ(labels[0].line, 1);
  EXPECT_EQ(labels[0].class_id, 0);
  EXPECT_EQ(labels[0].box_in_image, cv::Rect2d(80, 30, 40, 40));
  EXPECT_EQ(labels[1].line, 3);  // the blank line is counted, not kept
  EXPECT_EQ(labels[1].class_id, 1);
  EXPECT_NEAR(labels[1].box_in_image.x, 20, 1e-9);
  EXPECT_NEAR(labels[1].box_in_image.y, 20, 1e-9);
  EXPECT_NEAR(labels[1].box_in_image.width, 40, 1e-9);
  EXPECT_NEAR(labels[1].box_in_image.height, 40, 1e-9);
}

TEST(YoloLabels, MalformedLinesNameTheFileAndLine) {
  for (const char* text : {"0 0.5 0.5 0.2\n", "1.5 0.5 0.5 0.2 0.2\n", "-1 0.5 0.5 0.2 0.2\n",
                           "0 0.1 0.1 0.2 0.2 0.3\n"}) {
    auto parsed = parse_yolo_labels(std::string("0 0.5 0.5 0.1 0.1\n") + text, {10, 10}, "b.txt");
    ASSERT_TRUE(std::holds_alternative<std::string>(parsed)) << text;
    EXPECT_EQ(std::get<std::string>(parsed).rfind("b.txt:2: expected", 0), 0u) << text;
  }
}

TEST(YoloDataset, MissingLabelFileIsAnImageWithoutObjects) {
  auto read = read_yolo_labels("/nonexistent/labels/x.txt", {10, 10});
  ASSERT_TRUE(std::holds_alternative<Labels>(read));
  EXPECT_TRUE(std::get<Labels>(read).empty());
}

TEST(YoloDataset, ImagesAreListedByExtensionInOrder) {
  const auto dir = std::filesystem::temp_directory_path() / "camruler-yolo-dataset";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "sub.jpg");
  for (const char* name : {"b.JPG", "a.png", "c.txt", "d.webp"}) std::ofstream(dir / name) << "x";
  const auto images = list_dataset_images(dir);
  ASSERT_EQ(images.size(), 3u);
  EXPECT_EQ(images[0].filename(), "a.png");
  EXPECT_EQ(images[1].filename(), "b.JPG");
  EXPECT_EQ(images[2].filename(), "d.webp");
}

TEST(DetectionJson, RoundsScoresAndCornersAsTheCommandPrints) {
  detect::Detection d;
  d.box_in_image = cv::Rect2d(10.04, 20.06, 5.0, 7.25);
  d.class_id = 2;
  d.class_name = "cup";
  d.score = 0.87654f;
  const nlohmann::json entry = detected_image_to_json("p.jpg", {640, 480}, {d});
  EXPECT_EQ(entry["image"], "p.jpg");
  EXPECT_EQ(entry["image_size_wh"], nlohmann::json({640, 480}));
  const nlohmann::json& j = entry["detections"][0];
  EXPECT_EQ(j["class"], "cup");
  EXPECT_EQ(j["class_id"], 2);
  EXPECT_NEAR(j["score"].get<double>(), 0.877, 1e-6);
  EXPECT_EQ(j["xyxy"], nlohmann::json({10.0, 20.1, 15.0, 27.3}));
}

TEST(DetectionJson, MetricsNameClassesByIdOrNumber) {
  detect::DetectionMetrics m;
  m.map50 = 0.5;
  m.per_class.push_back({});
  m.per_class.back().class_id = 0;
  m.per_class.push_back({});
  m.per_class.back().class_id = 5;
  const nlohmann::json j = detection_metrics_to_json(m, {"sheet"});
  EXPECT_EQ(j["map50"], 0.5);
  EXPECT_EQ(j["per_class"][0]["class"], "sheet");
  EXPECT_EQ(j["per_class"][1]["class"], "5");
}

}  // namespace
}  // namespace camruler::io
