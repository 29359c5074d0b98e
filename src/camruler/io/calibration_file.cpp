#include "camruler/io/calibration_file.h"

#include <fstream>
#include <iterator>

namespace camruler::io {

bool open_calibration_file(const std::string& path, cv::FileStorage& fs) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::string text;
  text.resize(kMaxCalibrationFileBytes + 1);
  in.read(text.data(), std::streamsize(text.size()));
  text.resize(std::size_t(in.gcount()));
  if (text.empty() || text.size() > kMaxCalibrationFileBytes) return false;
  // A directive belongs at the very start; one further in sends the YAML parser into a loop.
  if (text.find("%YAML", 1) != std::string::npos) return false;
  try {
    return fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace camruler::io
