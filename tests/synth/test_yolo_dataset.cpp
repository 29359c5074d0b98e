// YOLO dataset labels and augmentation geometry (tiny images: runs in well under a second).
#include "camruler/synth/yolo_dataset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace camruler::synth {
namespace {

// A 40x30 grey image with one white box drawn where its label says.
LabelledImage tiny(const cv::Rect& box, int class_id = kYoloClassObject) {
  LabelledImage im;
  im.bgr = cv::Mat(30, 40, CV_8UC3, cv::Scalar(60, 60, 60));
  im.bgr(box).setTo(cv::Scalar(255, 255, 255));
  im.boxes.push_back({class_id, cv::Rect2d(box)});
  return im;
}

TEST(YoloDataset, FlipMapsBoxesExactly) {
  const LabelledImage in = tiny(cv::Rect(3, 5, 10, 8), kYoloClassSheet);
  const LabelledImage out = flip_horizontal(in);
  ASSERT_EQ(out.boxes.size(), 1u);
  EXPECT_EQ(out.boxes[0].class_id, kYoloClassSheet);
  EXPECT_EQ(out.boxes[0].box_in_image, cv::Rect2d(40 - 3 - 10, 5, 10, 8));
  // The pixels moved with the label: the flipped box is white, just outside it grey.
  EXPECT_EQ(out.bgr.at<cv::Vec3b>(5, 27)[0], 255);
  EXPECT_EQ(out.bgr.at<cv::Vec3b>(12, 36)[0], 255);
  EXPECT_EQ(out.bgr.at<cv::Vec3b>(5, 26)[0], 60);
  EXPECT_EQ(out.bgr.at<cv::Vec3b>(5, 37)[0], 60);
}

TEST(YoloDataset, RotationKeepsACentredBoxCentred) {
  const LabelledImage in = tiny(cv::Rect(16, 11, 8, 8));  // centre (20, 15) = image centre
  for (double deg : {-45.0, -30.0, -15.0, 15.0, 30.0, 45.0}) {
    const LabelledImage out = rotate_about_center(in, deg);
    ASSERT_EQ(out.boxes.size(), 1u) << deg;
    const auto& r = out.boxes[0].box_in_image;
    EXPECT_NEAR(r.x + r.width / 2, 20.0, 1e-9) << deg;
    EXPECT_NEAR(r.y + r.height / 2, 15.0, 1e-9) << deg;
    // A square's axis-aligned box grows by |cos| + |sin| when rotated.
    const double grow =
        std::abs(std::cos(deg * CV_PI / 180)) + std::abs(std::sin(deg * CV_PI / 180));
    EXPECT_NEAR(r.width, 8 * grow, 1e-9) << deg;
  }
}

TEST(YoloDataset, CropDropsBoxesOutsideAndClipsTheRest) {
  LabelledImage in = tiny(cv::Rect(0, 0, 6, 6));                    // outside the crop
  in.boxes.push_back({kYoloClassObject, cv::Rect2d(18, 8, 4, 4)});  // inside
  in.boxes.push_back({kYoloClassSheet, cv::Rect2d(36, 10, 6, 4)});  // 4 of 6 columns inside
  in.boxes.push_back({kYoloClassObject, cv::Rect2d(8, 10, 4, 4)});  // 2 of 4 columns: half
  in.boxes.push_back({kYoloClassObject, cv::Rect2d(7, 20, 4, 4)});  // 1 of 4 columns: dropped
  const LabelledImage out = crop_and_resize(in, cv::Rect(10, 0, 30, 30));
  ASSERT_EQ(out.boxes.size(), 3u);
  const double sx = 40.0 / 30.0;
  EXPECT_EQ(out.boxes[0].box_in_image, cv::Rect2d((18 - 10) * sx, 8, 4 * sx, 4));
  EXPECT_EQ(out.boxes[1].class_id, kYoloClassSheet);
  EXPECT_EQ(out.boxes[1].box_in_image, cv::Rect2d((36 - 10) * sx, 10, 4 * sx, 4));
  EXPECT_EQ(out.boxes[2].box_in_image, cv::Rect2d(0, 10, 2 * sx, 4));
  EXPECT_EQ(out.bgr.size(), in.bgr.size());
}

TEST(YoloDataset, MosaicPlacesQuartersAtHalfScale) {
  std::vector<LabelledImage> four;
  for (int k = 0; k < 4; ++k) four.push_back(tiny(cv::Rect(4, 6, 8, 10)));
  const LabelledImage out = mosaic(four, cv::Size(40, 30));
  ASSERT_EQ(out.boxes.size(), 4u);
  EXPECT_EQ(out.boxes[0].box_in_image, cv::Rect2d(2, 3, 4, 5));
  EXPECT_EQ(out.boxes[3].box_in_image, cv::Rect2d(22, 18, 4, 5));
}

TEST(YoloDataset, SplitIs80_10_10ForTwentyImages) {
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 20; ++i) ++counts[int(split_for_index(i))];
  EXPECT_EQ(counts[0], 16);
  EXPECT_EQ(counts[1], 2);
  EXPECT_EQ(counts[2], 2);
  EXPECT_STREQ(split_name(split_for_index(8)), "val");
  EXPECT_STREQ(split_name(split_for_index(19)), "test");
}

TEST(YoloDataset, GeneratedLabelsAreNormalisedAndDeterministic) {
  YoloDatasetOptions options;
  options.width = 160;
  options.height = 120;
  options.seed = 5;
  options.augment.mosaic_probability = 0.5;
  int sheets = 0;
  for (int i = 0; i < 6; ++i) {
    const LabelledImage im = yolo_dataset_image(options, i);
    ASSERT_EQ(im.bgr.size(), cv::Size(160, 120)) << i;
    std::istringstream lines(yolo_label_text(im));
    int cls = -1, n = 0;
    double cx, cy, w, h;
    while (lines >> cls >> cx >> cy >> w >> h) {
      ++n;
      EXPECT_TRUE(cls == 0 || cls == 1);
      sheets += cls == 0;
      for (double v : {cx, cy, w, h}) {
        EXPECT_GE(v, 0.0) << i;
        EXPECT_LE(v, 1.0) << i;
      }
      EXPECT_GT(w, 0.0);
      EXPECT_LE(cx - w / 2, 1.0 + 1e-6);
      EXPECT_GE(cx + w / 2, -1e-6);
    }
    EXPECT_EQ(n, int(im.boxes.size()));
    EXPECT_EQ(yolo_label_text(yolo_dataset_image(options, i)), yolo_label_text(im)) << i;
  }
  EXPECT_GT(sheets, 0);  // the sheet survives most augmentations
}

TEST(YoloDataset, DataYamlNamesTheTwoClasses) {
  const std::string yaml = yolo_data_yaml("/data/x");
  EXPECT_NE(yaml.find("path: /data/x\n"), std::string::npos);
  EXPECT_NE(yaml.find("val: images/val\n"), std::string::npos);
  EXPECT_NE(yaml.find("nc: 2\n"), std::string::npos);
  EXPECT_NE(yaml.find("names: [A4_Sheet, Object]"), std::string::npos);
}

}  // namespace
}  // namespace camruler::synth
