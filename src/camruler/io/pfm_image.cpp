#include "camruler/io/pfm_image.h"

#include <filesystem>
#include <fstream>
#include <utility>

namespace camruler::io {

std::optional<cv::Mat> read_pfm(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t file_bytes = std::filesystem::file_size(path, ec);
  if (ec) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  std::string kind;
  long long w = 0, h = 0;
  double scale = 0;
  if (!(in >> kind >> w >> h >> scale) || kind != "Pf" || w <= 0 || h <= 0) return std::nullopt;
  // The header's size must fit in the file before any pixel is allocated.
  if (w > (1 << 16) || h > (1 << 16) || std::uintmax_t(w * h) * sizeof(float) > file_bytes)
    return std::nullopt;
  in.get();
  cv::Mat m(int(h), int(w), CV_32F);
  for (int r = int(h) - 1; r >= 0; --r)  // PFM rows run bottom to top
    if (!in.read(reinterpret_cast<char*>(m.ptr<float>(r)), std::streamsize(w * sizeof(float))))
      return std::nullopt;
  if (scale > 0) {  // big-endian
    for (int r = 0; r < m.rows; ++r)
      for (int c = 0; c < m.cols; ++c) {
        auto* b = reinterpret_cast<unsigned char*>(&m.at<float>(r, c));
        std::swap(b[0], b[3]);
        std::swap(b[1], b[2]);
      }
  }
  return m;
}

}  // namespace camruler::io
