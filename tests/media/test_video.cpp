#include "camruler/media/opencv_media_loader.h"
#include "camruler/media/video_capture.h"
#include "camruler/media/video_writer.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace camruler::media {
namespace {

TEST(OpenCvMediaPlugin, IsFoundBesideTheBuiltPrograms) {
  const auto loaded = load_opencv_media();
  ASSERT_TRUE(std::holds_alternative<const OpenCvMedia*>(loaded)) << std::get<std::string>(loaded);
  EXPECT_NE(opencv_media(), nullptr);
  EXPECT_EQ(opencv_media_problem(), "");
}

TEST(VideoWriterAndCapture, FramesRoundTrip) {
  const auto path = std::filesystem::temp_directory_path() / "camruler-media-video.avi";
  const cv::Size size(64, 48);
  {
    VideoWriter writer(path.string(), VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, size);
    ASSERT_TRUE(writer.isOpened());
    for (int f = 0; f < 5; ++f) writer.write(cv::Mat(size, CV_8UC3, cv::Scalar::all(40 * f)));
  }
  VideoCapture capture;
  ASSERT_TRUE(capture.open(path.string()));
  EXPECT_DOUBLE_EQ(capture.get(cv::CAP_PROP_FPS), 25);
  int frames = 0;
  cv::Mat frame;
  while (capture.read(frame)) {
    EXPECT_EQ(frame.size(), size);
    EXPECT_NEAR(cv::mean(frame)[0], 40 * frames, 3);
    ++frames;
  }
  EXPECT_EQ(frames, 5);
  std::filesystem::remove(path);
}

TEST(VideoWriterAndCapture, FailAsOpenCvDoes) {
  VideoCapture capture;
  EXPECT_FALSE(capture.open("/no/such/video.mp4"));
  EXPECT_FALSE(capture.isOpened());
  cv::Mat frame;
  EXPECT_FALSE(capture.read(frame));
  VideoWriter writer;
  EXPECT_FALSE(writer.isOpened());
  writer.write(cv::Mat(4, 4, CV_8UC3));                            // nothing happens
  EXPECT_EQ(VideoWriter::fourcc('M', 'J', 'P', 'G'), 0x47504A4D);  // "MJPG", little-endian
}

}  // namespace
}  // namespace camruler::media
