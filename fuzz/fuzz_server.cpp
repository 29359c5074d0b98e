// The server's request handling in process, no socket: the bytes of one HTTP request are judged
// as the edge judges them (request_head.h), then answered as a worker answers an admitted request
// (WebServer::answer_in_memory): cpp-httplib's parser, the routes, the multipart and raw-body rules
// of POST /api/measure and /api/locate and the upload checks. The two handlers stand in for the
// measurement: they read the reference and unit fields with the real parsers and admit and decode
// the photo (and the background) under a tiny pixel limit, so that each input costs milliseconds.
// Every input must get one whole HTTP response with a status the API documents; a 500 is a bug.
#include "camruler/core/reference_spec.h"
#include "camruler/core/units.h"
#include "camruler/io/image_loader.h"
#include "camruler/server/request_head.h"
#include "camruler/server/upload_checks.h"
#include "camruler/server/web_server.h"

#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

namespace {

using camruler::server::ApiReply;
using camruler::server::Upload;

constexpr int kPort = 8080;

// A decoded image this small keeps every input fast; the code paths are those of a photo.
camruler::io::LoadOptions tiny_images() {
  camruler::io::LoadOptions options;
  options.max_megapixels = 0.02;
  options.max_megapixels_other_formats = 0.02;
  options.formats = camruler::io::ImageFormatSet::photo_formats();
  return options;
}

std::optional<ApiReply> decode(const std::string& bytes, const std::string& name) {
  if (auto refusal =
          camruler::server::refuse_upload(bytes, name, camruler::server::default_upload_policy()))
    return camruler::server::api_error(refusal->status, refusal->code, refusal->message);
  auto decoded = camruler::io::decode_image(std::vector<uint8_t>(bytes.begin(), bytes.end()), name,
                                            tiny_images());
  if (auto* error = std::get_if<camruler::io::LoadError>(&decoded))
    return camruler::server::api_error(camruler::server::upload_error_status(error->kind),
                                       camruler::server::upload_error_code(error->kind),
                                       error->message);
  if (std::get<cv::Mat>(decoded).total() > 20000) std::abort();  // over the limit it was given
  return std::nullopt;
}

ApiReply stand_in(const Upload& upload) {
  for (const auto& [key, value] : upload.fields) {
    std::string error;
    if (key == "reference" && !camruler::parse_reference_spec(value, &error))
      return camruler::server::api_error(400, "bad_field", error);
    if (key == "units" && !camruler::parse_length_unit(value))
      return camruler::server::api_error(400, "bad_field", "units");
  }
  if (auto refused = decode(upload.bytes, upload.name)) return *refused;
  if (!upload.background.empty())
    if (auto refused = decode(upload.background, "background")) return *refused;
  return {200, {{"name", upload.name}, {"mime", upload.mime}}};
}

camruler::server::WebServer& server() {
  static camruler::server::WebServer instance(
      {.host = "127.0.0.1", .port = kPort},
      {.measure = stand_in, .locate = stand_in, .locate_unavailable = ""});
  return instance;
}

int status_of(const std::string& response) {
  if (response.rfind("HTTP/1.1 ", 0) != 0 || response.size() < 12) return -1;
  return std::atoi(response.substr(9, 3).c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::set<int> documented = {200, 206, 400, 403, 404, 405, 408, 411, 413,
                                           414, 415, 416, 417, 422, 431, 501, 503, 505};
  static const camruler::server::HostPolicy policy("127.0.0.1", kPort);
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  auto admitted = camruler::server::admit_received_request(bytes, {}, policy);
  if (auto* refusal = std::get_if<camruler::server::EdgeRefusal>(&admitted)) {
    if (!documented.count(refusal->status) || refusal->code.empty()) std::abort();
    return 0;
  }
  const std::string response = server().answer_in_memory(std::get<std::string>(admitted));
  if (!documented.count(status_of(response))) {
    std::fprintf(stderr, "undocumented answer: %.200s\n", response.c_str());
    std::abort();
  }
  return 0;
}
