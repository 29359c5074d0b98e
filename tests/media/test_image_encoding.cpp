// The direct encoders write what OpenCV's imgcodecs writes (the test links imgcodecs to compare;
// the library does not).
#include "camruler/media/image_decoding.h"
#include "camruler/media/image_encoding.h"
#include "camruler/media/jpeg_encoder.h"
#include "camruler/media/png_encoder.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>

namespace camruler::media {
namespace {

// A picture with edges, gradients and noise, so that every coder stage has work to do.
cv::Mat test_picture(int type) {
  cv::Mat bgr(61, 83, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 83; ++x)
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(uint8_t(3 * x), uint8_t(8 * y), 90);
  if (type == CV_8UC3) return bgr;
  cv::Mat out;
  if (type == CV_8UC1) cv::extractChannel(bgr, out, 1);
  if (type == CV_8UC4) {
    cv::Mat alpha(bgr.size(), CV_8UC1, cv::Scalar(200));
    cv::merge(std::vector<cv::Mat>{bgr, alpha}, out);  // B, G, R and a constant alpha
  }
  return out;
}

std::vector<uint8_t> opencv_encoded(const std::string& ext, const cv::Mat& image,
                                    const std::vector<int>& params = {}) {
  std::vector<uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(ext, image, bytes, params));
  return bytes;
}

TEST(JpegEncoder, WritesOpenCvsBytes) {
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4}) {
    const cv::Mat image = test_picture(type);
    for (int quality : {95, 92, 40}) {
      const auto ours = encode_jpeg(image, quality);
      ASSERT_TRUE(ours.has_value());
      EXPECT_EQ(*ours, opencv_encoded(".jpg", image, {cv::IMWRITE_JPEG_QUALITY, quality}))
          << "type " << type << " quality " << quality;
    }
  }
}

TEST(PngEncoder, WritesOpenCvsBytes) {
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4}) {
    const cv::Mat image = test_picture(type);
    EXPECT_EQ(*encode_png(image), opencv_encoded(".png", image)) << "type " << type;
    EXPECT_EQ(*encode_png(image, 6),
              opencv_encoded(".png", image, {cv::IMWRITE_PNG_COMPRESSION, 6}))
        << "type " << type;
  }
}

TEST(Encoders, RefuseWhatTheyCannotWrite) {
  EXPECT_FALSE(encode_jpeg(cv::Mat()).has_value());
  EXPECT_FALSE(encode_jpeg(cv::Mat(4, 4, CV_16UC3, cv::Scalar::all(1))).has_value());
  EXPECT_FALSE(encode_png(cv::Mat(4, 4, CV_8UC2, cv::Scalar::all(1))).has_value());
}

TEST(EncodeImage, OtherFormatsAndParametersGoThroughThePlugin) {
  const cv::Mat image = test_picture(CV_8UC3);
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(encode_image(".bmp", image, bytes));
  EXPECT_EQ(bytes, opencv_encoded(".bmp", image));
  const std::vector<int> progressive{cv::IMWRITE_JPEG_QUALITY, 90, cv::IMWRITE_JPEG_PROGRESSIVE, 1};
  ASSERT_TRUE(encode_image(".jpg", image, bytes, progressive));
  EXPECT_EQ(bytes, opencv_encoded(".jpg", image, progressive));
  ASSERT_TRUE(encode_image("JPG", image, bytes));
  EXPECT_EQ(bytes, opencv_encoded(".jpg", image));
}

TEST(WriteImage, FilesReadBackAsWritten) {
  const auto dir = std::filesystem::temp_directory_path() / "camruler-media-write-image";
  std::filesystem::create_directories(dir);
  const cv::Mat image = test_picture(CV_8UC3);
  for (const char* name : {"a.png", "a.JPG", "a.bmp", "a.tif"}) {
    const std::string path = (dir / name).string();
    ASSERT_TRUE(write_image(path, image)) << name;
    EXPECT_EQ(cv::norm(read_image(path, cv::IMREAD_UNCHANGED),
                       cv::imread(path, cv::IMREAD_UNCHANGED), cv::NORM_INF),
              0)
        << name;
  }
  EXPECT_EQ(cv::norm(read_image((dir / "a.png").string()), image, cv::NORM_INF), 0);
  EXPECT_FALSE(write_image((dir / "no-such-folder" / "a.png").string(), image));
  EXPECT_FALSE(write_image((dir / "a.unknown-format").string(), image));
  std::filesystem::remove_all(dir);
}

TEST(DecodeImage, IsOpenCvsDecode) {
  const cv::Mat image = test_picture(CV_8UC3);
  for (const char* ext : {".png", ".jpg", ".bmp"}) {
    const std::vector<uint8_t> bytes = opencv_encoded(ext, image);
    for (int flags : {cv::IMREAD_COLOR, cv::IMREAD_GRAYSCALE})
      EXPECT_EQ(cv::norm(decode_image(bytes, flags), cv::imdecode(bytes, flags), cv::NORM_INF), 0)
          << ext << " flags " << flags;
  }
  EXPECT_TRUE(decode_image(std::vector<uint8_t>{1, 2, 3}).empty());
  EXPECT_TRUE(decode_image(std::vector<uint8_t>{}).empty());
}

}  // namespace
}  // namespace camruler::media
