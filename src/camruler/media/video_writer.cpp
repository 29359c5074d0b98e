#include "camruler/media/video_writer.h"

#include "camruler/media/opencv_media_loader.h"

namespace camruler::media {

bool VideoWriter::open(const std::string& path, int fourcc, double fps, cv::Size frame_size,
                       bool is_color) {
  sink_.reset();
  const OpenCvMedia* media = opencv_media();
  if (!media) return false;
  sink_ = media->video_sink();
  return sink_->open(path, fourcc, fps, frame_size, is_color);
}

}  // namespace camruler::media
