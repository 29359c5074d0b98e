// Frame sources of the stereo commands: image sequences (a glob, a folder or a list), video
// files, cameras (a V4L2 index such as 0, or a device path such as /dev/video2), and one
// side-by-side stereo stream split into its halves. Frames of the two sides are paired by order.
#pragma once

#include "camruler/media/video_capture.h"

#include <opencv2/core.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace camruler::app {

// One side: a sequence of BGR frames.
class FrameSource {
 public:
  // Opens `spec`; on failure returns nullptr and sets `error` to one sentence.
  static std::unique_ptr<FrameSource> open(const std::string& spec, std::string& error);
  // The next frame, or nullopt at the end. `error` is set when a frame cannot be read.
  std::optional<cv::Mat> next(std::string& error);
  const std::string& spec() const { return spec_; }
  bool is_live() const { return live_; }
  // Number of frames when known in advance (image lists), else -1.
  long frame_count() const { return files_.empty() ? -1 : long(files_.size()); }

 private:
  std::string spec_;
  std::vector<std::string> files_;
  size_t next_file_ = 0;
  media::VideoCapture capture_;
  bool live_ = false;
};

// Expands a glob, a folder (its images, sorted) or a single file into a sorted list of paths.
std::vector<std::string> expand_images(const std::string& spec);

struct StereoPair {
  cv::Mat left, right;
};

// Two sides, or one side-by-side stream (left half, right half).
class StereoSource {
 public:
  static std::unique_ptr<StereoSource> open_pair(const std::string& left, const std::string& right,
                                                 std::string& error);
  static std::unique_ptr<StereoSource> open_side_by_side(const std::string& spec,
                                                         std::string& error);
  // The next pair; nullopt at the end or on an error (then `error` is set: unreadable frame,
  // sides of different sizes, or one side ending before the other).
  std::optional<StereoPair> next(std::string& error);
  long frames_read() const { return frames_; }

 private:
  std::unique_ptr<FrameSource> left_, right_;
  bool side_by_side_ = false;
  long frames_ = 0;
};

}  // namespace camruler::app
