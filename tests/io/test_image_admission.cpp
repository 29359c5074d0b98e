// Image admission: formats from magic bytes, sizes read by each format's own decoder library, and
// refusals before decoding (over the limit, not accepted, no pixels), on images written here by
// OpenCV and on hand-made headers that claim huge images.
#include "camruler/io/image_admission.h"
#include "camruler/io/image_loader.h"
#include "hostile_images.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>
#include <string>

namespace camruler::io {
namespace {

std::vector<uint8_t> encoded(const std::string& ext, cv::Size size) {
  cv::Mat image(size, CV_8UC3, cv::Scalar(30, 160, 220));
  cv::circle(image, {size.width / 3, size.height / 2}, size.height / 4, {250, 250, 250}, -1);
  std::vector<uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(ext, image, bytes)) << ext;
  return bytes;
}

std::vector<uint8_t> bytes_of(const std::string& s) {
  return {s.begin(), s.end()};
}

TEST(ImageFormat, SniffedFromMagicBytes) {
  EXPECT_EQ(sniff_image_format(bytes_of("\xFF\xD8\xFF\xE0....")), ImageFormat::kJpeg);
  EXPECT_EQ(sniff_image_format(bytes_of("\x89PNG\r\n\x1A\n....")), ImageFormat::kPng);
  EXPECT_EQ(sniff_image_format(bytes_of(std::string("II*\0....", 8))), ImageFormat::kTiff);
  EXPECT_EQ(sniff_image_format(bytes_of(std::string("MM\0*....", 8))), ImageFormat::kTiff);
  EXPECT_EQ(sniff_image_format(bytes_of("BM" + std::string(30, '\x01'))), ImageFormat::kBmp);
  EXPECT_EQ(sniff_image_format(bytes_of(std::string("RIFF\x10\0\0\0WEBPVP8 ", 16))),
            ImageFormat::kWebp);
  EXPECT_FALSE(sniff_image_format(bytes_of("\xFF\xD8")));
  EXPECT_FALSE(sniff_image_format(bytes_of("GIF89a")));
  EXPECT_FALSE(sniff_image_format({}));
}

TEST(ImageFormat, SetsDescribeThemselves) {
  EXPECT_EQ(ImageFormatSet::all().describe(), "JPEG, PNG, TIFF, BMP or WebP");
  EXPECT_EQ(ImageFormatSet::photo_formats().describe(), "JPEG, PNG or WebP");
  EXPECT_FALSE(ImageFormatSet::photo_formats().contains(ImageFormat::kTiff));
  EXPECT_TRUE(
      ImageFormatSet::photo_formats().with(ImageFormat::kTiff).contains(ImageFormat::kTiff));
}

TEST(ImageAdmission, ReadsTheSizeOfEveryFormat) {
  const struct {
    const char* ext;
    ImageFormat format;
  } cases[] = {{".jpg", ImageFormat::kJpeg},
               {".png", ImageFormat::kPng},
               {".webp", ImageFormat::kWebp},
               {".tiff", ImageFormat::kTiff},
               {".bmp", ImageFormat::kBmp}};
  for (const auto& c : cases) {
    auto header = read_image_header(encoded(c.ext, {123, 45}));
    ASSERT_TRUE(std::holds_alternative<ImageHeader>(header)) << c.ext;
    const ImageHeader& h = std::get<ImageHeader>(header);
    EXPECT_EQ(h.format, c.format) << c.ext;
    EXPECT_EQ(h.width, 123) << c.ext;
    EXPECT_EQ(h.height, 45) << c.ext;
  }
}

TEST(ImageAdmission, AFillByteBeforeTheFrameHidesNoSize) {
  const auto jpeg = testing::jpeg_claiming(32000, 32000);
  EXPECT_LT(jpeg.size(), 1000u);
  auto admitted = admit_image(jpeg, "bomb.jpg", {});
  ASSERT_TRUE(std::holds_alternative<LoadError>(admitted));
  const LoadError& e = std::get<LoadError>(admitted);
  EXPECT_EQ(e.status, LoadErrorKind::kTooLarge);
  EXPECT_NE(e.message.find("bomb.jpg: the image is 32000x32000, over the limit of 200 megapixels"),
            std::string::npos)
      << e.message;
}

TEST(ImageAdmission, ATinyJpegCannotClaimALargeImage) {
  // Under the pixel limit, but 700 bytes cannot hold one bit per block of 196 megapixels.
  auto admitted = admit_image(testing::jpeg_claiming(14000, 14000), "cut.jpg", {});
  ASSERT_TRUE(std::holds_alternative<LoadError>(admitted));
  EXPECT_EQ(std::get<LoadError>(admitted).status, LoadErrorKind::kTruncated);
  EXPECT_NE(std::get<LoadError>(admitted).message.find("14000x14000"), std::string::npos);
}

TEST(ImageAdmission, WebpAndTiffBombsAreRefusedFromTheirHeaders) {
  auto webp = admit_image(testing::webp_of_one_colour(16383, 16383), "bomb.webp", {});
  ASSERT_TRUE(std::holds_alternative<LoadError>(webp));
  EXPECT_EQ(std::get<LoadError>(webp).status, LoadErrorKind::kTooLarge);
  EXPECT_NE(std::get<LoadError>(webp).message.find("16383x16383"), std::string::npos);
  // 144 MP: under the JPEG limit, over the limit of formats decoded at full size only.
  auto tiff = admit_image(testing::tiff_of_one_value(12000, 12000), "bomb.tiff", {});
  ASSERT_TRUE(std::holds_alternative<LoadError>(tiff));
  EXPECT_EQ(std::get<LoadError>(tiff).status, LoadErrorKind::kTooLarge);
  EXPECT_NE(std::get<LoadError>(tiff).message.find("over the limit of 100 megapixels for TIFF"),
            std::string::npos)
      << std::get<LoadError>(tiff).message;
}

TEST(ImageAdmission, TheBombGeneratorsMakeRealImages) {
  // Small versions of the bombs decode to their one colour: the refusals above are not the
  // decoders failing on broken files.
  auto webp = decode_image(testing::webp_of_one_colour(64, 48), "small.webp");
  ASSERT_TRUE(std::holds_alternative<cv::Mat>(webp));
  EXPECT_EQ(std::get<cv::Mat>(webp).size(), cv::Size(64, 48));
  EXPECT_EQ(std::get<cv::Mat>(webp).at<cv::Vec3b>(47, 63), cv::Vec3b(90, 150, 120));
  auto tiff = decode_image(testing::tiff_of_one_value(300, 200), "small.tiff");
  ASSERT_TRUE(std::holds_alternative<cv::Mat>(tiff));
  EXPECT_EQ(std::get<cv::Mat>(tiff).size(), cv::Size(300, 200));
  EXPECT_EQ(std::get<cv::Mat>(tiff).at<cv::Vec3b>(199, 299), cv::Vec3b(200, 200, 200));
}

TEST(ImageAdmission, FormatsOutsideThePolicyAreRefused) {
  AdmissionPolicy policy;
  policy.formats = ImageFormatSet::photo_formats();
  for (const char* ext : {".tiff", ".bmp"}) {
    auto admitted = admit_image(encoded(ext, {20, 10}), "scan", policy);
    ASSERT_TRUE(std::holds_alternative<LoadError>(admitted)) << ext;
    EXPECT_EQ(std::get<LoadError>(admitted).status, LoadErrorKind::kNotAnImage);
    EXPECT_NE(std::get<LoadError>(admitted).message.find("(JPEG, PNG or WebP expected)"),
              std::string::npos);
  }
  EXPECT_TRUE(
      std::holds_alternative<ImageHeader>(admit_image(encoded(".png", {20, 10}), "p", policy)));
}

TEST(ImageAdmission, BmpHeightMayBeNegative) {
  auto bmp = encoded(".bmp", {20, 10});
  const int32_t top_down = -10;
  std::memcpy(bmp.data() + 22, &top_down, 4);
  auto header = read_image_header(bmp);
  ASSERT_TRUE(std::holds_alternative<ImageHeader>(header));
  EXPECT_EQ(std::get<ImageHeader>(header).height, 10);
  // A negative width is no image (OpenCV refuses it too).
  const int32_t negative = -20;
  std::memcpy(bmp.data() + 18, &negative, 4);
  auto admitted = admit_image(bmp, "b.bmp", {});
  ASSERT_TRUE(std::holds_alternative<LoadError>(admitted));
  EXPECT_EQ(std::get<LoadError>(admitted).status, LoadErrorKind::kNotAnImage);
}

TEST(ImageAdmission, BrokenHeadersAreNotImages) {
  auto text = admit_image(bytes_of("shopping list: milk, eggs\n"), "notes.jpg", {});
  ASSERT_TRUE(std::holds_alternative<LoadError>(text));
  EXPECT_EQ(std::get<LoadError>(text).message,
            "notes.jpg: not a readable image (JPEG, PNG, TIFF, BMP or WebP expected)");
  auto png = bytes_of(std::string("\x89PNG\r\n\x1A\n", 8) + std::string(200, '\0'));
  EXPECT_EQ(std::get<LoadError>(admit_image(png, "x.png", {})).status, LoadErrorKind::kNotAnImage);
  auto tiff = bytes_of(std::string("II*\0\xFF\xFF\xFF\x7F", 8));
  EXPECT_EQ(std::get<LoadError>(admit_image(tiff, "x.tif", {})).status, LoadErrorKind::kNotAnImage);
  auto webp = bytes_of(std::string("RIFF\x10\0\0\0WEBPVP8 ", 16));
  EXPECT_EQ(std::get<LoadError>(admit_image(webp, "x.webp", {})).status,
            LoadErrorKind::kNotAnImage);
  EXPECT_EQ(std::get<LoadError>(admit_image({}, "e.jpg", {})).status, LoadErrorKind::kEmpty);
}

}  // namespace
}  // namespace camruler::io
