#include "stereo_input.h"

#include "camruler/io/image_loader.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace camruler::app {

namespace {

bool has_glob_chars(const std::string& s) {
  return s.find_first_of("*?[") != std::string::npos;
}

bool is_image_name(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* e : {".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff", ".webp", ".ppm", ".pgm"})
    if (ext == e) return true;
  return false;
}

bool is_integer(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

}  // namespace

std::vector<std::string> expand_images(const std::string& spec) {
  std::vector<std::string> files;
  namespace fs = std::filesystem;
  std::error_code ec;
  if (has_glob_chars(spec)) {
    std::vector<cv::String> found;
    try {
      cv::glob(spec, found, false);
    } catch (const cv::Exception&) {
    }
    for (const auto& f : found)
      if (is_image_name(f)) files.push_back(f);
  } else if (fs::is_directory(spec, ec)) {
    for (const auto& entry : fs::directory_iterator(spec, ec))
      if (entry.is_regular_file() && is_image_name(entry.path().string()))
        files.push_back(entry.path().string());
  } else if (is_image_name(spec)) {
    files.push_back(spec);
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::unique_ptr<FrameSource> FrameSource::open(const std::string& spec, std::string& error) {
  auto source = std::unique_ptr<FrameSource>(new FrameSource());
  source->spec_ = spec;
  namespace fs = std::filesystem;
  std::error_code ec;
  if (has_glob_chars(spec) || fs::is_directory(spec, ec) || is_image_name(spec)) {
    source->files_ = expand_images(spec);
    if (source->files_.empty()) {
      error = "no images match " + spec;
      return nullptr;
    }
    if (source->files_.size() == 1 && !fs::exists(source->files_[0], ec)) {
      error = "image " + spec + " does not exist";
      return nullptr;
    }
    return source;
  }
  const bool camera = is_integer(spec) || spec.rfind("/dev/video", 0) == 0;
  try {
    if (is_integer(spec))
      source->capture_.open(std::stoi(spec), cv::CAP_ANY);
    else if (camera)
      source->capture_.open(spec, cv::CAP_V4L2);
    else if (fs::exists(spec, ec))
      source->capture_.open(spec, cv::CAP_ANY);
  } catch (const cv::Exception&) {
  }
  if (!source->capture_.isOpened()) {
    if (camera)
      error = "camera " + spec + " cannot be opened (is it connected and not in use?)";
    else if (!fs::exists(spec, ec))
      error =
          spec + " does not exist (give a video file, an image glob, a folder or a camera index)";
    else
      error = spec + " is not a video this OpenCV build can read";
    return nullptr;
  }
  source->live_ = camera;
  return source;
}

std::optional<cv::Mat> FrameSource::next(std::string& error) {
  if (!files_.empty()) {
    if (next_file_ >= files_.size()) return std::nullopt;
    const std::string& path = files_[next_file_++];
    auto loaded = io::load_image(path);
    if (auto* e = std::get_if<io::LoadError>(&loaded)) {
      error = e->message;
      return std::nullopt;
    }
    return std::get<cv::Mat>(loaded);
  }
  cv::Mat frame;
  try {
    if (!capture_.read(frame) || frame.empty()) return std::nullopt;
  } catch (const cv::Exception& e) {
    error = "cannot read a frame from " + spec_ + ": " + e.err;
    return std::nullopt;
  }
  if (frame.channels() == 1) cv::cvtColor(frame, frame, cv::COLOR_GRAY2BGR);
  return frame;
}

std::unique_ptr<StereoSource> StereoSource::open_pair(const std::string& left,
                                                      const std::string& right,
                                                      std::string& error) {
  auto source = std::unique_ptr<StereoSource>(new StereoSource());
  source->left_ = FrameSource::open(left, error);
  if (!source->left_) return nullptr;
  source->right_ = FrameSource::open(right, error);
  if (!source->right_) return nullptr;
  const long nl = source->left_->frame_count(), nr = source->right_->frame_count();
  if (nl >= 0 && nr >= 0 && nl != nr) {
    error = "the left side has " + std::to_string(nl) + " images and the right side " +
            std::to_string(nr) + "; frames are paired by order, so both need the same number";
    return nullptr;
  }
  return source;
}

std::unique_ptr<StereoSource> StereoSource::open_side_by_side(const std::string& spec,
                                                              std::string& error) {
  auto source = std::unique_ptr<StereoSource>(new StereoSource());
  source->left_ = FrameSource::open(spec, error);
  if (!source->left_) return nullptr;
  source->side_by_side_ = true;
  return source;
}

std::optional<StereoPair> StereoSource::next(std::string& error) {
  auto l = left_->next(error);
  if (!error.empty()) {
    error = "frame " + std::to_string(frames_ + 1) + ": " + error;
    return std::nullopt;
  }
  if (side_by_side_) {
    if (!l) return std::nullopt;
    if (l->cols % 2) {
      error =
          "a side-by-side frame must have an even width (it is " + std::to_string(l->cols) + ")";
      return std::nullopt;
    }
    ++frames_;
    const int half = l->cols / 2;
    return StereoPair{(*l)(cv::Rect(0, 0, half, l->rows)).clone(),
                      (*l)(cv::Rect(half, 0, half, l->rows)).clone()};
  }
  auto r = right_->next(error);
  if (!error.empty()) {
    error = "frame " + std::to_string(frames_ + 1) + ": " + error;
    return std::nullopt;
  }
  if (!l && !r) return std::nullopt;
  if (!l || !r) {
    error = std::string("the ") + (l ? "right" : "left") + " side ended after " +
            std::to_string(frames_) + " frames while the other goes on; both need the same length";
    return std::nullopt;
  }
  if (l->size() != r->size()) {
    error = "frame " + std::to_string(frames_ + 1) + ": the left image is " +
            std::to_string(l->cols) + "x" + std::to_string(l->rows) + " but the right one " +
            std::to_string(r->cols) + "x" + std::to_string(r->rows);
    return std::nullopt;
  }
  ++frames_;
  return StereoPair{*l, *r};
}

}  // namespace camruler::app
