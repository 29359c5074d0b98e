#include "camruler/io/stereo_image_list.h"

#include "camruler/io/calibration_file.h"

#include <opencv2/core.hpp>

#include <filesystem>

namespace camruler::io {

std::variant<StereoImageList, std::string> read_stereo_image_list(const std::string& path) {
  cv::FileStorage fs;
  try {
    if (!open_calibration_file(path, fs)) return "cannot read the image list " + path;
  } catch (const cv::Exception&) {
    return path + " is not an OpenCV image list (XML/YAML with an imagelist sequence)";
  }
  const cv::FileNode list = fs["imagelist"];
  if (list.type() != cv::FileNode::SEQ || list.size() % 2)
    return path + " needs an `imagelist` with an even number of names (left, right, ...)";
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  StereoImageList pairs;
  bool is_left = true;
  for (const cv::FileNode& n : list) {
    std::string name = std::string(n);
    if (std::filesystem::path(name).is_relative()) name = (dir / name).string();
    (is_left ? pairs.left : pairs.right).push_back(name);
    is_left = !is_left;
  }
  return pairs;
}

}  // namespace camruler::io
