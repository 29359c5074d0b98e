// The interface between camruler and its OpenCV media plugin (libcamruler_opencv_media.so): the
// parts of OpenCV's imgcodecs and videoio that camruler does not do itself. Those two libraries
// pull in GStreamer, FFmpeg, GDAL and HDF5 (about 230 shared libraries) whose loading costs more
// than most commands' work, so they live in a shared object that is loaded on first use
// (opencv_media_loader.h) and never by a command that does not read video or unusual formats.
//
// Host and plugin are built together, by the same compiler, from this header: the C++ classes
// cross the boundary as they are. The plugin catches OpenCV's exceptions and reports failure as
// OpenCV's functions do (false, an empty image, a capture that is not opened).
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace camruler::media {

// cv::VideoCapture's interface (api and property ids are OpenCV's: cv::CAP_ANY, cv::CAP_PROP_FPS).
class VideoSource {
 public:
  virtual ~VideoSource() = default;
  virtual bool open_file(const std::string& path, int api) = 0;
  virtual bool open_device(int index, int api) = 0;
  virtual bool is_opened() const = 0;
  virtual bool read(cv::Mat& frame) = 0;
  virtual double get(int property) const = 0;
  virtual bool set(int property, double value) = 0;
  virtual void release() = 0;
};

// cv::VideoWriter's interface (fourcc and property ids are OpenCV's).
class VideoSink {
 public:
  virtual ~VideoSink() = default;
  virtual bool open(const std::string& path, int fourcc, double fps, cv::Size frame_size,
                    bool is_color) = 0;
  virtual bool is_opened() const = 0;
  virtual void write(const cv::Mat& frame) = 0;
  virtual double get(int property) const = 0;
  virtual bool set(int property, double value) = 0;
  virtual void release() = 0;
};

class OpenCvMedia {
 public:
  virtual ~OpenCvMedia() = default;
  // cv::imdecode, cv::imread, cv::imencode and cv::imwrite with OpenCV's flags and parameters.
  virtual cv::Mat decode(std::span<const uint8_t> bytes, int flags) const = 0;
  virtual cv::Mat read(const std::string& path, int flags) const = 0;
  virtual bool encode(const std::string& extension, const cv::Mat& image,
                      std::vector<uint8_t>& bytes, const std::vector<int>& params) const = 0;
  virtual bool write(const std::string& path, const cv::Mat& image,
                     const std::vector<int>& params) const = 0;
  virtual std::unique_ptr<VideoSource> video_source() const = 0;
  virtual std::unique_ptr<VideoSink> video_sink() const = 0;
};

}  // namespace camruler::media

// The plugin's one exported symbol. Its name carries the interface's version: a plugin built
// from another version of this header is not found rather than called wrongly.
extern "C" const camruler::media::OpenCvMedia* camruler_opencv_media_v1();
