#include "camruler/io/file_hash.h"

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace camruler::io {

std::optional<std::string> file_content_hash(const std::string& path) {
  // Only regular files end: a device or a pipe named in a calibration (/dev/zero) would be read
  // for ever.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64-bit offset basis
  std::array<char, 1 << 16> block;
  while (in) {
    in.read(block.data(), std::streamsize(block.size()));
    const std::streamsize n = in.gcount();
    for (std::streamsize k = 0; k < n; ++k) {
      h ^= std::uint64_t(static_cast<unsigned char>(block[size_t(k)]));
      h *= 1099511628211ull;  // FNV-1a 64-bit prime
    }
  }
  if (in.bad()) return std::nullopt;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return std::string("fnv1a64:") + hex;
}

}  // namespace camruler::io
