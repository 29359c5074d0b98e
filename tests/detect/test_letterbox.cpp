#include "camruler/detect/letterbox.h"

#include <gtest/gtest.h>

#include <random>

namespace camruler::detect {
namespace {

TEST(Letterbox, PortraitImageIsCenteredHorizontally) {
  // bus.jpg's size: 554 x 740 into 640 x 640.
  const Letterbox lb = letterbox_for({554, 740}, {640, 640});
  EXPECT_DOUBLE_EQ(lb.gain, 640.0 / 740);
  EXPECT_EQ(lb.scaled_size, cv::Size(479, 640));  // round(554 * 0.8649) = 479
  EXPECT_EQ(lb.left, 80);                         // round((640 - 479) / 2 - 0.1) = round(80.4)
  EXPECT_EQ(lb.top, 0);
}

TEST(Letterbox, OddPaddingPutsTheExtraColumnRightAndBottom) {
  // dw = 0.5: left = round(0.4) = 0, right = round(0.6) = 1, as Ultralytics.
  const Letterbox lb = letterbox_for({31, 32}, {32, 32});
  EXPECT_EQ(lb.left, 0);
  const cv::Mat image(32, 31, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Mat boxed = letterbox_image(image, lb);
  ASSERT_EQ(boxed.size(), cv::Size(32, 32));
  EXPECT_EQ(boxed.at<cv::Vec3b>(5, 30), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(boxed.at<cv::Vec3b>(5, 31), cv::Vec3b(114, 114, 114));
}

TEST(Letterbox, PadsWith114AndKeepsTheImage) {
  cv::Mat image(100, 200, CV_8UC3, cv::Scalar(10, 20, 30));
  const Letterbox lb = letterbox_for(image.size(), {64, 64});
  EXPECT_EQ(lb.scaled_size, cv::Size(64, 32));
  EXPECT_EQ(lb.top, 16);
  const cv::Mat boxed = letterbox_image(image, lb);
  EXPECT_EQ(boxed.at<cv::Vec3b>(0, 0), cv::Vec3b(114, 114, 114));
  EXPECT_EQ(boxed.at<cv::Vec3b>(63, 63), cv::Vec3b(114, 114, 114));
  EXPECT_EQ(boxed.at<cv::Vec3b>(32, 32), cv::Vec3b(10, 20, 30));
}

TEST(Letterbox, UnletterboxInvertsLetterbox) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> side(16, 3000);
  for (int trial = 0; trial < 200; ++trial) {
    const cv::Size image(side(rng), side(rng));
    const int input = 32 * std::uniform_int_distribution<int>(5, 40)(rng);
    const Letterbox lb = letterbox_for(image, {input, input});
    std::uniform_real_distribution<double> u(0, 1);
    const double x1 = u(rng) * image.width, x2 = x1 + u(rng) * (image.width - x1);
    const double y1 = u(rng) * image.height, y2 = y1 + u(rng) * (image.height - y1);
    const cv::Rect2d box(x1, y1, x2 - x1, y2 - y1);
    const cv::Rect2d back = image_from_input(input_from_image(box, lb), lb);
    EXPECT_NEAR(back.x, box.x, 1e-9 * image.width);
    EXPECT_NEAR(back.y, box.y, 1e-9 * image.height);
    EXPECT_NEAR(back.width, box.width, 1e-9 * image.width);
    EXPECT_NEAR(back.height, box.height, 1e-9 * image.height);
  }
}

TEST(Letterbox, UnletterboxClipsToTheImage) {
  const Letterbox lb = letterbox_for({554, 740}, {640, 640});
  const cv::Rect2d back = image_from_input(cv::Rect2d(0, -10, 640, 700), lb);
  EXPECT_DOUBLE_EQ(back.x, 0);
  EXPECT_DOUBLE_EQ(back.y, 0);
  EXPECT_DOUBLE_EQ(back.x + back.width, 554);
  EXPECT_DOUBLE_EQ(back.y + back.height, 740);
}

TEST(Letterbox, RectInputIsTheFrameScaledToTheLongSideRoundedUpToTheStride) {
  EXPECT_EQ(rect_input_size({640, 480}, 480), cv::Size(480, 384));   // 480x360 padded to 384
  EXPECT_EQ(rect_input_size({640, 480}, 640), cv::Size(640, 480));   // already multiples of 32
  EXPECT_EQ(rect_input_size({1242, 375}, 640), cv::Size(640, 224));  // KITTI: 640x193
  EXPECT_EQ(rect_input_size({480, 640}, 480), cv::Size(384, 480));   // portrait
  EXPECT_EQ(rect_input_size({0, 480}, 480), cv::Size());
  // The rectangle keeps the letterbox gain of the square input: same detections, less padding.
  const Letterbox square = letterbox_for({640, 480}, {480, 480});
  const Letterbox rect = letterbox_for({640, 480}, rect_input_size({640, 480}, 480));
  EXPECT_DOUBLE_EQ(rect.gain, square.gain);
  EXPECT_EQ(rect.scaled_size, square.scaled_size);
  EXPECT_EQ(rect.top, 12);
  EXPECT_EQ(rect.left, 0);
}

}  // namespace
}  // namespace camruler::detect
