#include "camruler/server/upload_checks.h"

#include <cctype>

namespace camruler::server {

std::optional<std::string> sniff_image_type(std::string_view b) {
  auto starts = [&](std::string_view magic, size_t at = 0) {
    return b.size() >= at + magic.size() && b.substr(at, magic.size()) == magic;
  };
  if (starts("\xFF\xD8\xFF")) return "image/jpeg";
  if (starts("\x89PNG\r\n\x1A\n")) return "image/png";
  if (starts(std::string_view("II*\0", 4)) || starts(std::string_view("MM\0*", 4)))
    return "image/tiff";
  if (starts("BM") && b.size() >= 26) return "image/bmp";
  if (starts("RIFF") && starts("WEBP", 8)) return "image/webp";
  return std::nullopt;
}

std::string display_name(std::string_view client_name) {
  // Both separators: a Windows browser may send "C:\Users\me\photo.jpg".
  if (auto slash = client_name.find_last_of("/\\"); slash != std::string_view::npos)
    client_name.remove_prefix(slash + 1);
  std::string name;
  for (char c : client_name) {
    if (name.size() >= 100) break;
    const unsigned char u = static_cast<unsigned char>(c);
    const bool plain = std::isalnum(u) || c == '.' || c == '-' || c == '_' || c == ' ';
    name.push_back(plain && u < 128 ? c : '_');
  }
  // Leading dots would make "..": harmless as a label, but confusing.
  while (!name.empty() && (name.front() == '.' || name.front() == ' ')) name.erase(name.begin());
  while (!name.empty() && name.back() == ' ') name.pop_back();
  return name.empty() ? "upload" : name;
}

}  // namespace camruler::server
