// A short fingerprint of a file's bytes, to tell whether a file named in a calibration is still
// the one it was made from. FNV-1a (64 bits): catches any replaced or edited photo, not meant to
// resist someone forging a collision on purpose.
#pragma once

#include <optional>
#include <string>

namespace camruler::io {

// "fnv1a64:" followed by 16 lower-case hex digits; nullopt when the file cannot be read or is not
// a regular file. Reads in fixed-size blocks, so any file size is fine.
std::optional<std::string> file_content_hash(const std::string& path);

}  // namespace camruler::io
