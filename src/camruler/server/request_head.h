// The request line and headers of one HTTP/1.x request, read and judged before any of the body is
// received: the sizes, framing and addressing the server accepts, and the refusal (status, code,
// sentence) for everything else. Framing is stricter than cpp-httplib's own parser (CRLF only, no
// folded or duplicated length headers), so that the two can never read one request differently.
//
//   if (auto refusal = check_partial_head(bytes_so_far, limits)) answer(*refusal);
//   auto head = parse_request_head(bytes.substr(0, head_end));   // RequestHead or a refusal
//   if (auto refusal = admit_request(std::get<RequestHead>(head), policy)) answer(*refusal);
#pragma once

#include "camruler/server/host_policy.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace camruler::server {

struct HeadLimits {
  std::size_t max_request_line = 4096;  // method, target and version; beyond it: 414
  std::size_t max_head = 16384;         // request line and all headers; beyond it: 431
  std::size_t max_headers = 100;        // header lines; beyond it: 431
  std::uint64_t max_body = 50u << 20;   // Content-Length; beyond it: 413
};

struct EdgeRefusal {
  int status = 400;
  std::string code;     // the API error code ("length_required", ...)
  std::string message;  // one sentence for the user
};

struct RequestHead {
  std::string method;
  std::string target;
  std::string version;                                       // "HTTP/1.1"
  std::vector<std::pair<std::string, std::string>> headers;  // names in lower case, values trimmed
  std::uint64_t content_length = 0;                          // 0 when absent

  // The value of the header `name` (lower case), nullopt when absent.
  std::optional<std::string_view> header(std::string_view name) const;
};

// The head terminator "\r\n\r\n": its end (the first body byte), or nullopt while incomplete.
std::optional<std::size_t> find_head_end(std::string_view received);

// Judges an incomplete head as it arrives: too long a request line (414) or head (431), a bare LF
// or a control byte (400). nullopt: keep reading.
std::optional<EdgeRefusal> check_partial_head(std::string_view received, const HeadLimits& limits);

// `head` runs up to and including the empty line.
std::variant<RequestHead, EdgeRefusal> parse_request_head(std::string_view head,
                                                          const HeadLimits& limits);

// What the server refuses before reading a body: a foreign Host (DNS rebinding) or Origin (another
// web page), a body without Content-Length or over the limit, Transfer-Encoding (chunked bodies
// have no length to check in advance), Content-Encoding (a small gzip body can inflate to
// gigabytes), and more than one range (a response built of thousands of parts).
std::optional<EdgeRefusal> admit_request(const RequestHead& head, const HostPolicy& policy);

// The head as cpp-httplib is to read it: rebuilt from what was parsed, so that both read the same
// request, and without Expect (the edge answers that itself). Ends with the empty line.
std::string rebuild_request_head(const RequestHead& head);

// A request already whole in memory (head and body) judged as the edge judges one arriving: the
// bytes a worker is handed (head rebuilt, body cut to its Content-Length) or the edge's refusal
// (a body shorter than announced is the edge's timeout, 408). For the fuzz harness and tests.
std::variant<std::string, EdgeRefusal> admit_received_request(std::string_view bytes,
                                                              const HeadLimits& limits,
                                                              const HostPolicy& policy);

}  // namespace camruler::server
