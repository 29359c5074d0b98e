#include "camruler/server/upload_checks.h"

#include "camruler/server/http_status.h"

#include <cctype>

namespace camruler::server {

namespace {

std::span<const uint8_t> as_bytes(std::string_view s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

}  // namespace

const char* upload_error_code(io::LoadErrorKind kind) {
  switch (kind) {
    case io::LoadErrorKind::kEmpty:
      return "empty_upload";
    case io::LoadErrorKind::kTruncated:
      return "truncated_image";
    case io::LoadErrorKind::kTooLarge:
      return "image_too_large";
    default:
      break;
  }
  return "unsupported_media_type";
}

int upload_error_status(io::LoadErrorKind kind) {
  return http_status(kind);
}

std::optional<std::string> sniff_image_type(std::string_view bytes, io::ImageFormatSet accepted) {
  auto format = io::sniff_image_format(as_bytes(bytes));
  if (!format || !accepted.contains(*format)) return std::nullopt;
  return io::mime_type(*format);
}

io::AdmissionPolicy default_upload_policy() {
  io::AdmissionPolicy policy;
  policy.formats = io::ImageFormatSet::photo_formats();
  policy.max_megapixels_jpeg = 100.0;
  policy.max_megapixels_other = 100.0;
  return policy;
}

std::optional<UploadRefusal> refuse_upload(std::string_view bytes, const std::string& name,
                                           const io::AdmissionPolicy& policy) {
  auto admitted = io::admit_image(as_bytes(bytes), name, policy);
  const auto* error = std::get_if<io::LoadError>(&admitted);
  if (!error) return std::nullopt;
  return UploadRefusal{http_status(error->status), upload_error_code(error->status),
                       error->message + "."};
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
