// Writing video files: cv::VideoWriter's members (same names, arguments and results), with
// OpenCV's videoio in the media plugin (opencv_media.h) loaded by the first open.
//
//   media::VideoWriter writer(path, media::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30, size);
//   if (!writer.isOpened()) ...              // media::opencv_media_problem() says if the plugin
//   writer.write(frame);                     // is why
#pragma once

#include "camruler/media/opencv_media.h"

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>  // OpenCV's property ids only

#include <memory>
#include <string>

namespace camruler::media {

class VideoWriter {
 public:
  VideoWriter() = default;
  VideoWriter(const std::string& path, int fourcc, double fps, cv::Size frame_size,
              bool is_color = true) {
    open(path, fourcc, fps, frame_size, is_color);
  }
  VideoWriter(VideoWriter&&) noexcept = default;
  VideoWriter& operator=(VideoWriter&&) noexcept = default;

  // cv::VideoWriter::fourcc, without calling into videoio.
  static constexpr int fourcc(char c1, char c2, char c3, char c4) {
    return (c1 & 255) + ((c2 & 255) << 8) + ((c3 & 255) << 16) + ((c4 & 255) << 24);
  }

  bool open(const std::string& path, int fourcc, double fps, cv::Size frame_size,
            bool is_color = true);
  bool isOpened() const { return sink_ && sink_->is_opened(); }
  void write(const cv::Mat& frame) {
    if (sink_) sink_->write(frame);
  }
  double get(int property) const { return sink_ ? sink_->get(property) : 0.0; }
  bool set(int property, double value) { return sink_ && sink_->set(property, value); }
  void release() { sink_.reset(); }

 private:
  std::unique_ptr<VideoSink> sink_;
};

}  // namespace camruler::media
