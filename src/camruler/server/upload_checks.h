// Checks on what a client uploads, before any decoding: the file's real type from its first bytes
// (the declared Content-Type is the client's word, not a fact), its size from its header as the
// decoder will read it (io/image_admission.h), and the name it gave, reduced to a harmless label.
// Nothing a client sends is ever used as a file-system path.
//
//   if (!sniff_image_type(bytes)) return 415;             // not JPEG/PNG/WebP
//   if (auto no = refuse_upload(bytes, name, policy)) return no->status;   // 413 for a bomb
//   std::string name = display_name("../../etc/passwd");  // "passwd"
#pragma once

#include "camruler/io/image_admission.h"
#include "camruler/io/image_format.h"

#include <optional>
#include <string>
#include <string_view>

namespace camruler::server {

// "image/jpeg", "image/png" or "image/webp" (and "image/tiff", "image/bmp" when accepted) from
// the magic bytes, or nullopt for anything else (including an empty or too short body). TIFF and
// BMP are off by default: nobody photographs in them, and their decoders are a large surface.
std::optional<std::string> sniff_image_type(
    std::string_view bytes, io::ImageFormatSet accepted = io::ImageFormatSet::photo_formats());

struct UploadRefusal {
  int status = 0;    // 400, 413 or 415
  std::string code;  // the API's error code: "image_too_large", ...
  std::string message;
};

// The reply for an image that cannot be loaded, by kind: the API's error code and HTTP status
// (docs/WEB_API.md), the same wherever the failure is found.
const char* upload_error_code(io::LoadErrorKind kind);
int upload_error_status(io::LoadErrorKind kind);

// What the server defaults to: photo formats only, and the decoded-size limit of the services.
io::AdmissionPolicy default_upload_policy();

// The image admission on an upload: nullopt when it may be decoded, else the reply's status,
// error code and sentence (empty 400, truncated 400, over the limit 413, not accepted 415).
std::optional<UploadRefusal> refuse_upload(std::string_view bytes, const std::string& name,
                                           const io::AdmissionPolicy& policy);

// The upload's name as a label for the JSON report: the last path component, characters other
// than letters, digits, '.', '-', '_' and ' ' replaced by '_', at most 100 characters; "upload"
// when nothing is left. Never used to open a file.
std::string display_name(std::string_view client_name);

}  // namespace camruler::server
