#include "camruler/io/calibration_file.h"

#include <fstream>
#include <string_view>

namespace camruler::io {
namespace {

// YAML as OpenCV and camruler write it: one "%YAML:1.0" directive line, then at most one "---"
// document start as the second line, and no other directive or document marker. OpenCV's parser
// loops forever on some stray markers ("---%YAML", "----[" after a directive without its line
// end), so they are refused rather than handed to it. XML and JSON go to their own parsers.
bool plain_yaml_layout(const std::string& text) {
  if (text.starts_with("<") || text.starts_with("{")) return true;
  std::size_t line_start = 0;
  for (int line = 0; line_start < text.size(); ++line) {
    std::size_t end = text.find('\n', line_start);
    if (end == std::string::npos) end = text.size();
    const std::string_view l(text.data() + line_start, end - line_start);
    if (line == 0 && l.starts_with("%YAML")) {
      if (l.find_first_not_of("%YAML: .0123456789\r") != std::string_view::npos) return false;
    } else if (line == 1 && (l == "---" || l == "---\r")) {
    } else if (l.starts_with("%") || l.starts_with("---") || l.starts_with("...")) {
      return false;
    }
    line_start = end + 1;
  }
  return true;
}

// Calibration files are plain ASCII text; OpenCV's parsers crash or loop on some control and
// high bytes (a NUL inside an XML attribute dereferences null), so none is handed to them.
bool plain_ascii_text(const std::string& text) {
  for (const char c : text) {
    const auto b = static_cast<unsigned char>(c);
    if (b >= 0x7f || (b < 0x20 && b != '\n' && b != '\r' && b != '\t')) return false;
  }
  return true;
}

}  // namespace

bool open_calibration_file(const std::string& path, cv::FileStorage& fs) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::string text;
  text.resize(kMaxCalibrationFileBytes + 1);
  in.read(text.data(), std::streamsize(text.size()));
  text.resize(std::size_t(in.gcount()));
  if (text.empty() || text.size() > kMaxCalibrationFileBytes) return false;
  if (!plain_ascii_text(text) || text.find("%YAML", 1) != std::string::npos ||
      !plain_yaml_layout(text))
    return false;
  try {
    return fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace camruler::io
