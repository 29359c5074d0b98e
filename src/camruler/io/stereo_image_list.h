// OpenCV's stereo image list (samples/data/stereo_calib.xml): an `imagelist` sequence of left,
// right, left, right, ... names, relative to the list's folder.
#pragma once

#include <string>
#include <variant>
#include <vector>

namespace camruler::io {

struct StereoImageList {
  std::vector<std::string> left, right;  // paired by index
};

// The pairs, or one sentence saying why the file is not such a list.
std::variant<StereoImageList, std::string> read_stereo_image_list(const std::string& path);

}  // namespace camruler::io
