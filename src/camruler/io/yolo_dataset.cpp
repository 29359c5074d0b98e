#include "camruler/io/yolo_dataset.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace camruler::io {
namespace {

// A polygon x1 y1 x2 y2 ... (after the class) as its box centre and size.
void polygon_box(const std::vector<double>& v, double& cx, double& cy, double& w, double& h) {
  double x0 = 1, y0 = 1, x1 = 0, y1 = 0;
  for (std::size_t i = 1; i + 1 < v.size(); i += 2) {
    x0 = std::min(x0, v[i]), x1 = std::max(x1, v[i]);
    y0 = std::min(y0, v[i + 1]), y1 = std::max(y1, v[i + 1]);
  }
  cx = (x0 + x1) / 2, cy = (y0 + y1) / 2, w = x1 - x0, h = y1 - y0;
}

}  // namespace

std::variant<std::vector<YoloLabel>, std::string> parse_yolo_labels(const std::string& text,
                                                                    cv::Size image,
                                                                    const std::string& name) {
  std::vector<YoloLabel> labels;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream s(line);
    std::vector<double> v;
    double x;
    while (s >> x) v.push_back(x);
    if (v.empty()) continue;
    if (v.size() < 5 || (v.size() > 5 && v.size() % 2 == 0) || v[0] < 0 || v[0] != std::floor(v[0]))
      return name + ":" + std::to_string(line_no) +
             ": expected 'class cx cy w h' (normalized) or a polygon";
    double cx = v[1], cy = v[2], w = v[3], h = v[4];
    if (v.size() > 5) polygon_box(v, cx, cy, w, h);
    labels.push_back({line_no, int(v[0]),
                      cv::Rect2d((cx - w / 2) * image.width, (cy - h / 2) * image.height,
                                 w * image.width, h * image.height)});
  }
  return labels;
}

std::variant<std::vector<YoloLabel>, std::string> read_yolo_labels(
    const std::filesystem::path& path, cv::Size image) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::vector<YoloLabel>{};
  std::string text(kMaxLabelFileBytes + 1, '\0');
  in.read(text.data(), std::streamsize(text.size()));
  text.resize(std::size_t(in.gcount()));
  if (text.size() > kMaxLabelFileBytes) return path.string() + ": over 16 MB, not a label file";
  return parse_yolo_labels(text, image, path.string());
}

std::vector<std::filesystem::path> list_dataset_images(const std::filesystem::path& folder) {
  static const std::set<std::string> kExt = {".jpg", ".jpeg", ".png", ".bmp",
                                             ".tif", ".tiff", ".webp"};
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (e.is_regular_file() && kExt.count(ext)) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace camruler::io
