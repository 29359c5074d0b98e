// Reading video files and cameras: cv::VideoCapture's members (same names, arguments and
// results), with OpenCV's videoio in the media plugin (opencv_media.h) loaded by the first open.
//
//   media::VideoCapture capture;
//   if (!capture.open("clip.mp4")) ...      // media::opencv_media_problem() says if the plugin
//   while (capture.read(frame)) ...         // is why
#pragma once

#include "camruler/media/opencv_media.h"

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>  // OpenCV's api and property ids only

#include <memory>
#include <string>

namespace camruler::media {

class VideoCapture {
 public:
  VideoCapture() = default;
  VideoCapture(VideoCapture&&) noexcept = default;
  VideoCapture& operator=(VideoCapture&&) noexcept = default;

  bool open(const std::string& path, int api = cv::CAP_ANY);
  bool open(int device_index, int api = cv::CAP_ANY);
  bool isOpened() const { return source_ && source_->is_opened(); }
  bool read(cv::Mat& frame) { return source_ && source_->read(frame); }
  double get(int property) const { return source_ ? source_->get(property) : 0.0; }
  bool set(int property, double value) { return source_ && source_->set(property, value); }
  void release() { source_.reset(); }

 private:
  std::unique_ptr<VideoSource> source_;
};

}  // namespace camruler::media
