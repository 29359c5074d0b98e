// The JPEG decoder against OpenCV's (the same libjpeg underneath: identical pixels), EXIF
// orientation for all eight values, and truncated files cut at several lengths: the rows the file
// holds decode as in the whole file, the rest is grey, and a file cut before any row is an error.
#include "camruler/io/image_loader.h"
#include "camruler/io/jpeg_decoder.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace camruler::io {
namespace {

cv::Mat textured(cv::Size size) {
  cv::Mat image(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      image.at<cv::Vec3b>(y, x) = cv::Vec3b(uint8_t(x * 7 + y), uint8_t(y * 3), uint8_t(x ^ y));
  cv::rectangle(image, {size.width / 4, size.height / 4, size.width / 3, size.height / 5},
                {255, 255, 255}, -1);
  return image;
}

std::vector<uint8_t> jpeg_of(const cv::Mat& image, bool progressive = false) {
  std::vector<uint8_t> bytes;
  cv::imencode(".jpg", image, bytes,
               {cv::IMWRITE_JPEG_QUALITY, 92, cv::IMWRITE_JPEG_PROGRESSIVE, progressive ? 1 : 0});
  return bytes;
}

// An APP1 segment holding only IFD0's Orientation tag, inserted right after SOI.
std::vector<uint8_t> with_orientation(std::vector<uint8_t> jpeg, int orientation) {
  const uint8_t payload[] = {'E',
                             'x',
                             'i',
                             'f',
                             0,
                             0,  // EXIF header
                             'I',
                             'I',
                             42,
                             0,
                             8,
                             0,
                             0,
                             0,  // TIFF header, IFD0 at 8
                             1,
                             0,  // one entry
                             0x12,
                             0x01,
                             3,
                             0,
                             1,
                             0,
                             0,
                             0,  // Orientation, SHORT, 1 value
                             uint8_t(orientation),
                             0,
                             0,
                             0,  // the value
                             0,
                             0,
                             0,
                             0};  // no next IFD
  std::vector<uint8_t> segment = {0xFF, 0xE1, 0, uint8_t(sizeof payload + 2)};
  segment.insert(segment.end(), std::begin(payload), std::end(payload));
  jpeg.insert(jpeg.begin() + 2, segment.begin(), segment.end());
  return jpeg;
}

double max_difference(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return 1e9;
  double d = 0;
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  cv::minMaxLoc(diff.reshape(1), nullptr, &d);
  return d;
}

TEST(JpegDecoder, MatchesOpenCvAtFullAndHalfSize) {
  const auto jpeg = jpeg_of(textured({301, 203}));
  auto full = decode_jpeg(jpeg, 1);
  ASSERT_TRUE(std::holds_alternative<DecodedJpeg>(full));
  EXPECT_EQ(max_difference(std::get<DecodedJpeg>(full).bgr, cv::imdecode(jpeg, cv::IMREAD_COLOR)),
            0);
  EXPECT_FALSE(std::get<DecodedJpeg>(full).truncated);
  auto half = decode_jpeg(jpeg, 2);
  ASSERT_TRUE(std::holds_alternative<DecodedJpeg>(half));
  EXPECT_EQ(std::get<DecodedJpeg>(half).bgr.size(), cv::Size(151, 102));
  EXPECT_EQ(max_difference(std::get<DecodedJpeg>(half).bgr,
                           cv::imdecode(jpeg, cv::IMREAD_REDUCED_COLOR_2)),
            0);
}

TEST(JpegDecoder, GreyJpegsBecomeBgr) {
  cv::Mat grey;
  cv::cvtColor(textured({64, 40}), grey, cv::COLOR_BGR2GRAY);
  const auto jpeg = jpeg_of(grey);
  auto decoded = decode_image(jpeg, "grey.jpg");
  ASSERT_TRUE(std::holds_alternative<cv::Mat>(decoded));
  EXPECT_EQ(max_difference(std::get<cv::Mat>(decoded), cv::imdecode(jpeg, cv::IMREAD_COLOR)), 0);
}

TEST(JpegDecoder, EveryExifOrientationAsOpenCvAppliesIt) {
  const auto plain = jpeg_of(textured({96, 64}));
  for (int orientation = 1; orientation <= 8; ++orientation) {
    const auto jpeg = with_orientation(plain, orientation);
    auto loaded = decode_image_reduced(jpeg, "o.jpg", {});
    ASSERT_TRUE(std::holds_alternative<LoadedImage>(loaded)) << orientation;
    const LoadedImage& li = std::get<LoadedImage>(loaded);
    const cv::Mat expected = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    EXPECT_EQ(max_difference(li.bgr, expected), 0) << "orientation " << orientation;
    EXPECT_EQ(li.original_size, expected.size()) << orientation;
  }
}

TEST(JpegDecoder, HalfSizeDecodeOfLargePhotos) {
  LoadOptions options;
  options.reduce_above_megapixels = 0.01;
  auto loaded =
      decode_image_reduced(with_orientation(jpeg_of(textured({300, 200})), 6), "r.jpg", options);
  ASSERT_TRUE(std::holds_alternative<LoadedImage>(loaded));
  const LoadedImage& li = std::get<LoadedImage>(loaded);
  EXPECT_EQ(li.reduction, 2);
  EXPECT_EQ(li.bgr.size(), cv::Size(100, 150));
  EXPECT_EQ(li.original_size, cv::Size(200, 300));
}

TEST(JpegDecoder, TruncatedFilesDecodeTheRowsTheyHold) {
  const cv::Mat image = textured({320, 480});
  const auto whole = jpeg_of(image);
  const cv::Mat reference = std::get<DecodedJpeg>(decode_jpeg(whole, 1)).bgr;
  int previous_rows = 0;
  for (double kept : {0.2, 0.45, 0.7, 0.95}) {
    SCOPED_TRACE(kept);
    const std::vector<uint8_t> cut(whole.begin(), whole.begin() + long(whole.size() * kept));
    auto decoded = decode_jpeg(cut, 1);
    ASSERT_TRUE(std::holds_alternative<DecodedJpeg>(decoded));
    const DecodedJpeg& d = std::get<DecodedJpeg>(decoded);
    EXPECT_TRUE(d.truncated);
    EXPECT_GT(d.rows_with_data, previous_rows);
    EXPECT_LT(d.rows_with_data, image.rows);
    previous_rows = d.rows_with_data;
    // Chroma upsampling blends a row with its neighbours: leave one block row either side.
    const int exact = std::max(0, d.rows_with_data - 16);
    EXPECT_EQ(max_difference(d.bgr.rowRange(0, exact), reference.rowRange(0, exact)), 0);
    // The block row where the data ends is decoded up to that block, then grey.
    const int grey_from = std::min(image.rows, d.rows_with_data + 16 + 1);
    const cv::Mat grey(image.rows - grey_from, image.cols, CV_8UC3, cv::Scalar(128, 128, 128));
    EXPECT_LE(max_difference(d.bgr.rowRange(grey_from, image.rows), grey), 1);
  }
}

TEST(JpegDecoder, TheLoadResultSaysWhatIsMissing) {
  const auto whole = with_orientation(jpeg_of(textured({320, 480})), 3);  // upside down
  const std::vector<uint8_t> cut(whole.begin(), whole.begin() + long(whole.size() * 0.6));
  auto loaded = decode_image_reduced(cut, "cut.jpg", {});
  ASSERT_TRUE(std::holds_alternative<LoadedImage>(loaded));
  const LoadedImage& li = std::get<LoadedImage>(loaded);
  EXPECT_TRUE(li.truncated);
  EXPECT_EQ(li.bgr.size(), cv::Size(320, 480));
  EXPECT_NE(li.truncation_note.find("the file is truncated: the top "), std::string::npos)
      << li.truncation_note;
  EXPECT_NE(li.truncation_note.find(" pixels of the photo are missing (shown grey)"),
            std::string::npos);
  auto whole_loaded = decode_image_reduced(whole, "whole.jpg", {});
  EXPECT_FALSE(std::get<LoadedImage>(whole_loaded).truncated);
  EXPECT_TRUE(std::get<LoadedImage>(whole_loaded).truncation_note.empty());
}

TEST(JpegDecoder, ProgressiveFilesCutAfterTheirFirstScanLoseDetailOnly) {
  const auto whole = jpeg_of(textured({320, 240}), true);
  const std::vector<uint8_t> cut(whole.begin(), whole.begin() + long(whole.size() * 0.8));
  auto decoded = decode_jpeg(cut, 1);
  ASSERT_TRUE(std::holds_alternative<DecodedJpeg>(decoded));
  const DecodedJpeg& d = std::get<DecodedJpeg>(decoded);
  EXPECT_TRUE(d.truncated);
  EXPECT_TRUE(d.detail_reduced);
  EXPECT_EQ(d.rows_with_data, 240);
}

TEST(JpegDecoder, FilesCutBeforeAnyRowAreErrors) {
  const auto whole = jpeg_of(textured({320, 480}));
  for (size_t kept : {size_t(3), size_t(100), size_t(700)}) {
    SCOPED_TRACE(kept);
    const std::vector<uint8_t> cut(whole.begin(), whole.begin() + long(kept));
    auto loaded = decode_image(cut, "cut.jpg");
    ASSERT_TRUE(std::holds_alternative<LoadError>(loaded));
    EXPECT_EQ(std::get<LoadError>(loaded).status, LoadErrorKind::kTruncated)
        << std::get<LoadError>(loaded).message;
    EXPECT_NE(std::get<LoadError>(loaded).message.find("cut.jpg: the JPEG file is truncated"),
              std::string::npos);
  }
}

// This phone photo was refused as truncated by a check for the end marker in the last bytes: its
// data is whole, then padding (15.8 KB of 0xD9 and zero bytes). It decodes exactly as imread's.
TEST(JpegDecoder, APhotoPaddedAfterItsEndIsWhole) {
  const std::filesystem::path path =
      CAMRULER_SHARED_DIR "/data/real_dev/santoshgunashekar__Object-Dimensions__image1.jpeg";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path << " (../shared is absent)";
  auto loaded = load_image_reduced(path.string(), {});
  ASSERT_TRUE(std::holds_alternative<LoadedImage>(loaded)) << std::get<LoadError>(loaded).message;
  const LoadedImage& li = std::get<LoadedImage>(loaded);
  EXPECT_FALSE(li.truncated);
  EXPECT_EQ(max_difference(li.bgr, cv::imread(path.string())), 0);
}

}  // namespace
}  // namespace camruler::io
