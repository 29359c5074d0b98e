// The OpenCV media plugin (opencv_media.h): imgcodecs and videoio behind camruler's interface.
#include "camruler/media/opencv_media.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

namespace camruler::media {
namespace {

// OpenCV reports some failures (a corrupt file, an unsupported codec) by throwing; callers of
// this interface get OpenCV's other failure signals instead.
template <typename F, typename T>
T or_on_exception(F&& f, T fallback) {
  try {
    return f();
  } catch (const cv::Exception&) {
    return fallback;
  }
}

class OpenCvVideoSource final : public VideoSource {
 public:
  bool open_file(const std::string& path, int api) override {
    return or_on_exception([&] { return capture_.open(path, api); }, false);
  }
  bool open_device(int index, int api) override {
    return or_on_exception([&] { return capture_.open(index, api); }, false);
  }
  bool is_opened() const override { return capture_.isOpened(); }
  bool read(cv::Mat& frame) override {
    return or_on_exception([&] { return capture_.read(frame); }, false);
  }
  double get(int property) const override { return capture_.get(property); }
  bool set(int property, double value) override { return capture_.set(property, value); }
  void release() override { capture_.release(); }

 private:
  cv::VideoCapture capture_;
};

class OpenCvVideoSink final : public VideoSink {
 public:
  bool open(const std::string& path, int fourcc, double fps, cv::Size frame_size,
            bool is_color) override {
    return or_on_exception([&] { return writer_.open(path, fourcc, fps, frame_size, is_color); },
                           false);
  }
  bool is_opened() const override { return writer_.isOpened(); }
  void write(const cv::Mat& frame) override {
    or_on_exception(
        [&] {
          writer_.write(frame);
          return true;
        },
        false);
  }
  double get(int property) const override { return writer_.get(property); }
  bool set(int property, double value) override { return writer_.set(property, value); }
  void release() override { writer_.release(); }

 private:
  cv::VideoWriter writer_;
};

class OpenCvMediaImpl final : public OpenCvMedia {
 public:
  cv::Mat decode(std::span<const uint8_t> bytes, int flags) const override {
    const cv::Mat buffer(1, int(bytes.size()), CV_8UC1, const_cast<uint8_t*>(bytes.data()));
    return or_on_exception([&] { return cv::imdecode(buffer, flags); }, cv::Mat());
  }
  cv::Mat read(const std::string& path, int flags) const override {
    return or_on_exception([&] { return cv::imread(path, flags); }, cv::Mat());
  }
  bool encode(const std::string& extension, const cv::Mat& image, std::vector<uint8_t>& bytes,
              const std::vector<int>& params) const override {
    return or_on_exception([&] { return cv::imencode(extension, image, bytes, params); }, false);
  }
  bool write(const std::string& path, const cv::Mat& image,
             const std::vector<int>& params) const override {
    return or_on_exception([&] { return cv::imwrite(path, image, params); }, false);
  }
  std::unique_ptr<VideoSource> video_source() const override {
    return std::make_unique<OpenCvVideoSource>();
  }
  std::unique_ptr<VideoSink> video_sink() const override {
    return std::make_unique<OpenCvVideoSink>();
  }
};

}  // namespace
}  // namespace camruler::media

// The one symbol the plugin exports (it is built with hidden visibility).
extern "C" __attribute__((visibility("default"))) const camruler::media::OpenCvMedia*
camruler_opencv_media_v1() {
  static const camruler::media::OpenCvMediaImpl media;
  return &media;
}
