// Checks on what a client uploads, before any decoding: the file's real type from its first bytes
// (the declared Content-Type is the client's word, not a fact), and the name it gave, reduced to a
// harmless label. Nothing a client sends is ever used as a file-system path.
//
//   if (!sniff_image_type(bytes)) return 415;             // not JPEG/PNG/TIFF/BMP/WebP
//   std::string name = display_name("../../etc/passwd");  // "passwd"
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace camruler::server {

// "image/jpeg", "image/png", "image/tiff", "image/bmp" or "image/webp" from the magic bytes, or
// nullopt for anything else (including an empty or too short body).
std::optional<std::string> sniff_image_type(std::string_view bytes);

// The upload's name as a label for the JSON report: the last path component, characters other
// than letters, digits, '.', '-', '_' and ' ' replaced by '_', at most 100 characters; "upload"
// when nothing is left. Never used to open a file.
std::string display_name(std::string_view client_name);

}  // namespace camruler::server
