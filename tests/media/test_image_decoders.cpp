// The direct PNG and WebP decoders give the pixels OpenCV's imdecode gives (the test links
// imgcodecs to compare; the library does not), for every sample layout a photo can have.
#include "camruler/media/png_decoder.h"
#include "camruler/media/webp_decoder.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <string>
#include <vector>

namespace camruler::media {
namespace {

cv::Mat picture(int depth, int channels) {
  cv::Mat bgr(47, 71, CV_8UC3);
  cv::RNG rng(11);
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 71; ++x) bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(uint8_t(3 * x), 40, 200);
  cv::Mat out = bgr;
  if (channels == 1) cv::extractChannel(bgr, out, 2);
  if (channels == 4) {
    cv::Mat alpha(bgr.size(), CV_8UC1);
    rng.fill(alpha, cv::RNG::UNIFORM, 0, 256);
    cv::merge(std::vector<cv::Mat>{bgr, alpha}, out);
  }
  if (depth == CV_16U) out.convertTo(out, CV_16U, 257.0, 3.0);  // low bytes that must be dropped
  return out;
}

std::vector<uint8_t> encoded(const cv::Mat& image, const std::string& ext,
                             const std::vector<int>& params = {}) {
  std::vector<uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(ext, image, bytes, params));
  return bytes;
}

void expect_same_pixels(const cv::Mat& ours, const std::vector<uint8_t>& bytes) {
  const cv::Mat theirs = cv::imdecode(bytes, cv::IMREAD_COLOR);
  ASSERT_FALSE(theirs.empty());
  ASSERT_FALSE(ours.empty());
  ASSERT_EQ(ours.type(), CV_8UC3);
  ASSERT_EQ(ours.size(), theirs.size());
  EXPECT_EQ(cv::norm(ours, theirs, cv::NORM_INF), 0.0);
}

TEST(PngDecoder, SamePixelsAsOpenCvForEveryLayout) {
  for (int depth : {CV_8U, CV_16U})
    for (int channels : {1, 3, 4}) {
      SCOPED_TRACE(std::to_string(depth) + " " + std::to_string(channels));
      const auto bytes = encoded(picture(depth, channels), ".png");
      expect_same_pixels(decode_png(bytes), bytes);
    }
  // One bit per sample (a scanned page, a mask).
  const cv::Mat mask = picture(CV_8U, 1) > 128;  // 0 or 255
  const auto bilevel = encoded(mask, ".png", {cv::IMWRITE_PNG_BILEVEL, 1});
  expect_same_pixels(decode_png(bilevel), bilevel);
}

TEST(PngDecoder, RefusesWhatIsNoCompletePng) {
  auto bytes = encoded(picture(CV_8U, 3), ".png");
  EXPECT_TRUE(decode_png({}).empty());
  EXPECT_TRUE(decode_png(std::vector<uint8_t>(bytes.begin(), bytes.begin() + 7)).empty());
  EXPECT_TRUE(decode_png(std::vector<uint8_t>(bytes.begin(), bytes.begin() + 100)).empty());
  std::vector<uint8_t> not_png(bytes.size(), 0x42);
  EXPECT_TRUE(decode_png(not_png).empty());
  EXPECT_FALSE(decode_png(bytes).empty());
}

TEST(WebpDecoder, SamePixelsAsOpenCvLossyLosslessAndWithAlpha) {
  for (int channels : {3, 4})
    for (int quality : {80, 101}) {  // above 100: lossless
      SCOPED_TRACE(std::to_string(channels) + " " + std::to_string(quality));
      const auto bytes =
          encoded(picture(CV_8U, channels), ".webp", {cv::IMWRITE_WEBP_QUALITY, quality});
      expect_same_pixels(decode_webp(bytes), bytes);
    }
}

TEST(WebpDecoder, RefusesWhatIsNoWebp) {
  auto bytes = encoded(picture(CV_8U, 3), ".webp", {cv::IMWRITE_WEBP_QUALITY, 90});
  EXPECT_TRUE(decode_webp({}).empty());
  EXPECT_TRUE(
      decode_webp(std::vector<uint8_t>(bytes.begin(), bytes.begin() + bytes.size() / 2)).empty());
  EXPECT_TRUE(decode_webp(encoded(picture(CV_8U, 3), ".png")).empty());
}

}  // namespace
}  // namespace camruler::media
