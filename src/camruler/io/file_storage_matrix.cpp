#include "camruler/io/file_storage_matrix.h"

#include <string>

namespace camruler::io {
namespace {

bool read_checked(const cv::FileNode& node, cv::Mat& out, int max_elements) {
  if (!node.isMap()) return false;
  const cv::FileNode rows = node["rows"], cols = node["cols"], dt = node["dt"], data = node["data"];
  if (!rows.isInt() || !cols.isInt() || !dt.isString() || !data.isSeq()) return false;
  const long long r = int(rows), c = int(cols);
  // "d", "f", "3d", ...: a channel count may lead the element type.
  const std::string type = std::string(dt);
  const long long channels = type.size() == 2 && type[0] >= '1' && type[0] <= '4' ? type[0] - '0'
                             : type.size() == 1                                   ? 1
                                                                                  : 0;
  if (r <= 0 || c <= 0 || channels == 0 || r * c * channels > max_elements) return false;
  if (static_cast<long long>(data.size()) != r * c * channels) return false;
  cv::Mat m;
  node >> m;
  if (m.empty()) return false;
  out = m;
  return true;
}

}  // namespace

bool read_small_matrix(const cv::FileNode& node, cv::Mat& out, int max_elements) {
  try {
    return read_checked(node, out, max_elements);
  } catch (const std::exception&) {  // OpenCV's parser throws on some malformed nodes
    return false;
  }
}

}  // namespace camruler::io
