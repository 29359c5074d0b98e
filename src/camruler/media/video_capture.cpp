#include "camruler/media/video_capture.h"

#include "camruler/media/opencv_media_loader.h"

namespace camruler::media {

bool VideoCapture::open(const std::string& path, int api) {
  source_.reset();
  const OpenCvMedia* media = opencv_media();
  if (!media) return false;
  source_ = media->video_source();
  return source_->open_file(path, api);
}

bool VideoCapture::open(int device_index, int api) {
  source_.reset();
  const OpenCvMedia* media = opencv_media();
  if (!media) return false;
  source_ = media->video_source();
  return source_->open_device(device_index, api);
}

}  // namespace camruler::media
