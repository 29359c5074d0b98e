// The prototype-mask decode on hand-made tensors with known answers.
#include "camruler/detect/prototype_masks.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>

namespace camruler::detect {
namespace {

// Prototypes [channels, h, w] with channel c at (x, y) = f(c, x, y).
template <class F>
std::vector<float> protos_of(int channels, int h, int w, F f) {
  std::vector<float> v(std::size_t(channels) * h * w);
  for (int c = 0; c < channels; ++c)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) v[(std::size_t(c) * h + y) * w + x] = f(c, x, y);
  return v;
}

double sigmoid(double x) {
  return 1 / (1 + std::exp(-x));
}

TEST(PrototypeMasks, ProbabilityIsTheSigmoidOfTheCoefficientSum) {
  const auto data = protos_of(2, 4, 4, [](int c, int x, int y) { return c == 0 ? x - y : 1.0f; });
  const PrototypeTensor protos{data.data(), 2, 4, 4};
  const float coeffs[] = {0.5f, -2.0f};
  const cv::Mat p = mask_probability_in_prototypes(protos, coeffs, {0, 0, 16, 16}, {16, 16});
  ASSERT_EQ(p.size(), cv::Size(4, 4));
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      EXPECT_NEAR(p.at<float>(y, x), sigmoid(0.5 * (x - y) - 2), 1e-6) << x << "," << y;
}

TEST(PrototypeMasks, CropKeepsPrototypePixelsInsideTheScaledBox) {
  // Input 32 x 32, prototypes 8 x 8: the box (6, 9)-(19, 19) is (1.5, 2.25)-(4.75, 4.75) in
  // prototype pixels, so columns 2..4 and rows 3..4 are kept (crop_mask: r >= x1 and r < x2).
  const auto data = protos_of(1, 8, 8, [](int, int, int) { return 10.0f; });
  const PrototypeTensor protos{data.data(), 1, 8, 8};
  const float coeffs[] = {1.0f};
  const cv::Mat p = mask_probability_in_prototypes(protos, coeffs, {6, 9, 13, 10}, {32, 32});
  EXPECT_EQ(cv::countNonZero(p), 6);
  EXPECT_EQ(cv::boundingRect(p > 0), cv::Rect(2, 3, 3, 2));
  EXPECT_NEAR(p.at<float>(3, 2), sigmoid(10), 1e-6);
}

TEST(PrototypeMasks, UpsampledMaskEndsExactlyAtTheBox) {
  // Everything is object: the crop (probability 1 inside, 0 outside) crosses 0.5 halfway between
  // prototype pixel centres, which for a box on prototype pixel edges is the box's edge. The
  // pixel next to an edge has 0.625, so a corner pixel, next to two, has 0.625^2 < 0.5: the
  // mask is the box without its four corner pixels.
  const auto data = protos_of(1, 8, 8, [](int, int, int) { return 10.0f; });
  const PrototypeTensor protos{data.data(), 1, 8, 8};
  const float coeffs[] = {1.0f};
  const cv::Rect box(8, 4, 16, 20);
  const cv::Mat p = mask_probability_in_input(protos, coeffs, box, {32, 32});
  ASSERT_EQ(p.size(), cv::Size(32, 32));
  const cv::Mat mask = p > 0.5f;
  EXPECT_EQ(cv::countNonZero(mask), box.area() - 4);
  EXPECT_EQ(cv::boundingRect(mask), box);
  EXPECT_EQ(mask.at<uint8_t>(box.tl()), 0);
  EXPECT_EQ(mask.at<uint8_t>(box.y, box.x + 1), 255);
  EXPECT_NEAR(p.at<float>(box.y, box.x + 1), 0.625 * 0.875 * sigmoid(10), 1e-6);
  EXPECT_NEAR(p.at<float>(box.tl()), 0.625 * 0.625 * sigmoid(10), 1e-6);
}

TEST(PrototypeMasks, LetterboxPaddingIsRemovedAndTheMaskScaledToTheImage) {
  // Image 64 x 32 into a 32 x 32 input: gain 0.5, scaled 32 x 16, 8 rows of padding on top.
  const Letterbox lb = letterbox_for({64, 32}, {32, 32});
  ASSERT_EQ(lb.top, 8);
  ASSERT_EQ(lb.left, 0);
  const float coeffs[] = {1.0f};
  // Left half of the prototypes is object: image columns 0..31 (input 0..15), all rows.
  const auto left = protos_of(1, 8, 8, [](int, int x, int) { return x < 4 ? 10.0f : -10.0f; });
  InstanceMask m = instance_mask_in_image({left.data(), 1, 8, 8}, coeffs, {0, 0, 32, 32}, lb);
  cv::Mat full = full_mask(m, lb.image_size);
  EXPECT_EQ(cv::countNonZero(full), 32 * 32);
  EXPECT_EQ(cv::boundingRect(full), cv::Rect(0, 0, 32, 32));
  // Prototype rows 3..4 are object: input rows 12..19, rows 4..11 of the unpadded part, image
  // rows 8..23.
  const auto band =
      protos_of(1, 8, 8, [](int, int, int y) { return y == 3 || y == 4 ? 10.0f : -10.0f; });
  m = instance_mask_in_image({band.data(), 1, 8, 8}, coeffs, {0, 0, 32, 32}, lb);
  full = full_mask(m, lb.image_size);
  EXPECT_EQ(cv::countNonZero(full), 16 * 64);
  EXPECT_EQ(cv::boundingRect(full), cv::Rect(0, 8, 64, 16));
  EXPECT_EQ(m.area(), 16 * 64);
}

TEST(PrototypeMasks, RoiIsTheBoxGrownByOnePrototypePixel) {
  const Letterbox lb = letterbox_for({320, 320}, {32, 32});  // gain 0.1
  const auto data = protos_of(1, 8, 8, [](int, int, int) { return 10.0f; });
  const float coeffs[] = {1.0f};
  const InstanceMask m = instance_mask_in_image({data.data(), 1, 8, 8}, coeffs, {8, 8, 8, 8}, lb);
  // Box (80, 80, 80, 80) in the image, margin 4 / 0.1 + 1 = 41 px.
  EXPECT_EQ(m.roi_in_image, cv::Rect(39, 39, 162, 162));
  EXPECT_EQ(m.mask.size(), m.roi_in_image.size());
  EXPECT_EQ(m.mask.type(), CV_8U);
  EXPECT_EQ(cv::boundingRect(m.mask), cv::Rect(41, 41, 80, 80));  // the box, in roi pixels
  EXPECT_EQ(m.mask.at<uint8_t>(41, 81), 255);  // the middle of the top edge is in,
  EXPECT_EQ(m.mask.at<uint8_t>(40, 81), 0);    // the pixel above it is out
}

TEST(PrototypeMasks, BoxOutsideTheInputGivesNoMask) {
  const Letterbox lb = letterbox_for({32, 32}, {32, 32});
  const auto data = protos_of(1, 8, 8, [](int, int, int) { return 10.0f; });
  const float coeffs[] = {1.0f};
  const InstanceMask m = instance_mask_in_image({data.data(), 1, 8, 8}, coeffs, {40, 40, 8, 8}, lb);
  EXPECT_EQ(m.area(), 0);
  const cv::Mat p =
      mask_probability_in_prototypes({data.data(), 1, 8, 8}, coeffs, {4, 4, 0, 8}, {32, 32});
  EXPECT_EQ(cv::countNonZero(p), 0);  // zero width
}

TEST(PrototypeMasks, RoiDecodeEqualsTheWholeImageResizes) {
  // Random prototypes through a letterbox with padding on both axes' sides: the roi-only decode
  // must give what cv::resize of the whole input map, unpadded, resized to the image gives.
  std::mt19937 rng(11);
  std::normal_distribution<float> n(0, 1);
  const auto data = protos_of(4, 16, 16, [&](int, int, int) { return 3 * n(rng); });
  const float coeffs[] = {0.8f, -0.5f, 0.3f, 1.1f};
  for (cv::Size image : {cv::Size(300, 200), cv::Size(90, 170), cv::Size(40, 40)}) {
    const Letterbox lb = letterbox_for(image, {64, 64});
    const cv::Rect2d box(9.3, 14.7, 37.1, 30.2);
    const PrototypeTensor protos{data.data(), 4, 16, 16};
    cv::Mat reference;
    const cv::Rect unpadded(lb.left, lb.top, lb.scaled_size.width, lb.scaled_size.height);
    cv::resize(mask_probability_in_input(protos, coeffs, box, {64, 64})(unpadded), reference, image,
               0, 0, cv::INTER_LINEAR);
    const cv::Mat got = full_mask(instance_mask_in_image(protos, coeffs, box, lb), image);
    const cv::Mat uncertain = cv::abs(reference - 0.5f) < 1e-4f;
    EXPECT_EQ(cv::countNonZero(((reference > 0.5f) ^ got) & ~uncertain), 0) << image;
    EXPECT_GT(cv::countNonZero(got), 0) << image;
  }
}

TEST(PrototypeMasks, ResizeRoiEqualsCvResize) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1);
  const cv::Size sources[] = {{8, 8}, {13, 7}, {160, 120}, {64, 64}};
  const cv::Size targets[] = {{32, 32}, {50, 23}, {97, 61}, {32, 32}};
  for (int i = 0; i < 4; ++i) {
    cv::Mat src(sources[i], CV_32F);
    for (int y = 0; y < src.rows; ++y)
      for (int x = 0; x < src.cols; ++x) src.at<float>(y, x) = u(rng);
    cv::Mat expected;
    cv::resize(src, expected, targets[i], 0, 0, cv::INTER_LINEAR);
    const cv::Rect rois[] = {cv::Rect(cv::Point(0, 0), targets[i]),
                             cv::Rect(3, 2, targets[i].width / 2, targets[i].height - 4)};
    for (const cv::Rect& roi : rois) {
      const cv::Mat got = resize_linear_roi(src, targets[i], roi);
      EXPECT_LT(cv::norm(got, expected(roi), cv::NORM_INF), 1e-5) << i << " " << roi;
    }
  }
}

}  // namespace
}  // namespace camruler::detect
