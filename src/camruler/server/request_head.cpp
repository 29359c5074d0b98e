#include "camruler/server/request_head.h"

#include <algorithm>
#include <cctype>

namespace camruler::server {
namespace {

EdgeRefusal bad_request(const std::string& why) {
  return {400, "bad_request", "The request could not be read: " + why + "."};
}

EdgeRefusal headers_too_large() {
  return {431, "headers_too_large", "The request headers are too large."};
}

// Bytes no request line or header may hold (TAB is allowed inside header values).
bool is_forbidden_byte(unsigned char c) {
  return (c < 0x20 && c != '\t' && c != '\r' && c != '\n') || c == 0x7f;
}

bool is_token_char(unsigned char c) {
  return std::isalnum(c) ||
         std::string_view("!#$%&'*+-.^_`|~").find(char(c)) != std::string_view::npos;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

std::optional<std::uint64_t> parse_length(std::string_view digits) {
  if (digits.empty() || digits.size() > 18) return std::nullopt;
  std::uint64_t value = 0;
  for (const char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + std::uint64_t(c - '0');
  }
  return value;
}

std::optional<EdgeRefusal> parse_request_line(std::string_view line, RequestHead& head) {
  const auto first = line.find(' ');
  const auto second = first == std::string_view::npos ? first : line.find(' ', first + 1);
  if (second == std::string_view::npos || line.find(' ', second + 1) != std::string_view::npos)
    return bad_request("the request line is not METHOD TARGET VERSION");
  head.method = std::string(line.substr(0, first));
  head.target = std::string(line.substr(first + 1, second - first - 1));
  head.version = std::string(line.substr(second + 1));
  if (head.method.empty() || !std::all_of(head.method.begin(), head.method.end(),
                                          [](unsigned char c) { return is_token_char(c); }))
    return bad_request("the method is not a word");
  if (head.target.empty() || head.target.front() != '/')
    return bad_request("the target is not a path");
  if (head.version != "HTTP/1.1" && head.version != "HTTP/1.0")
    return EdgeRefusal{505, "http_version_not_supported", "Only HTTP/1.0 and 1.1 are served."};
  return std::nullopt;
}

std::optional<EdgeRefusal> parse_header_line(std::string_view line, RequestHead& head) {
  if (line.front() == ' ' || line.front() == '\t')
    return bad_request("a header is folded over two lines");
  const auto colon = line.find(':');
  if (colon == std::string_view::npos || colon == 0)
    return bad_request("a header line has no name");
  const std::string_view name = line.substr(0, colon);
  if (!std::all_of(name.begin(), name.end(), [](unsigned char c) { return is_token_char(c); }))
    return bad_request("a header name holds a space or a symbol");
  head.headers.emplace_back(ascii_lower(name), std::string(trim(line.substr(colon + 1))));
  return std::nullopt;
}

std::optional<EdgeRefusal> check_length(RequestHead& head, const HeadLimits& limits) {
  int lengths = 0;
  for (const auto& [name, value] : head.headers) {
    if (name != "content-length") continue;
    if (++lengths > 1) return bad_request("Content-Length is given more than once");
    const auto length = parse_length(value);
    if (!length) return bad_request("Content-Length is not a number");
    head.content_length = *length;
  }
  const bool takes_body = head.method == "POST" || head.method == "PUT" || head.method == "PATCH";
  if (takes_body && lengths == 0)
    return EdgeRefusal{411, "length_required",
                       "Send the upload with a Content-Length header (a body of unknown length "
                       "is not accepted)."};
  if (head.content_length > limits.max_body)
    return EdgeRefusal{413, "payload_too_large",
                       "The upload is larger than the limit of " +
                           std::to_string(limits.max_body >> 20) + " MB; send a smaller photo."};
  return std::nullopt;
}

}  // namespace

std::optional<std::string_view> RequestHead::header(std::string_view name) const {
  for (const auto& [key, value] : headers)
    if (key == name) return std::string_view(value);
  return std::nullopt;
}

std::optional<std::size_t> find_head_end(std::string_view received) {
  const auto at = received.find("\r\n\r\n");
  if (at == std::string_view::npos) return std::nullopt;
  return at + 4;
}

std::optional<EdgeRefusal> check_partial_head(std::string_view received, const HeadLimits& limits) {
  const auto line_end = received.find("\r\n");
  const std::size_t line_length = line_end == std::string_view::npos ? received.size() : line_end;
  if (line_length > limits.max_request_line)
    return EdgeRefusal{414, "uri_too_long", "The request address is too long."};
  if (received.size() > limits.max_head) return headers_too_large();
  for (std::size_t i = 0; i < received.size(); ++i) {
    const auto c = static_cast<unsigned char>(received[i]);
    if (is_forbidden_byte(c)) return bad_request("the head holds a control character");
    if (c == '\n' && (i == 0 || received[i - 1] != '\r'))
      return bad_request("a line ends in LF without CR");
  }
  return std::nullopt;
}

std::variant<RequestHead, EdgeRefusal> parse_request_head(std::string_view head,
                                                          const HeadLimits& limits) {
  if (auto refusal = check_partial_head(head, limits)) return *refusal;
  RequestHead out;
  std::size_t at = 0;
  bool first = true;
  for (;;) {
    const auto end = head.find("\r\n", at);
    if (end == std::string_view::npos) return bad_request("the head does not end in an empty line");
    const std::string_view line = head.substr(at, end - at);
    at = end + 2;
    if (line.empty()) {
      if (first) return bad_request("the request line is empty");
      break;
    }
    auto refusal = first ? parse_request_line(line, out) : parse_header_line(line, out);
    if (refusal) return *refusal;
    if (out.headers.size() > limits.max_headers) return headers_too_large();
    first = false;
  }
  if (auto refusal = check_length(out, limits)) return *refusal;
  return out;
}

std::optional<EdgeRefusal> admit_request(const RequestHead& head, const HostPolicy& policy) {
  int hosts = 0;
  for (const auto& header : head.headers) hosts += header.first == "host";
  const auto host = head.header("host");
  if (hosts != 1) return bad_request("it needs exactly one Host header");
  if (!policy.host_allowed(*host))
    return EdgeRefusal{403, "forbidden_host",
                       "This server answers only requests addressed to " + policy.describe() +
                           " (see docs/SECURITY.md)."};
  if (const auto origin = head.header("origin"); origin && !policy.origin_allowed(*origin, *host))
    return EdgeRefusal{403, "forbidden_origin",
                       "Requests from other web pages are refused: open the camruler page "
                       "itself (see docs/SECURITY.md)."};
  if (head.header("transfer-encoding"))
    return EdgeRefusal{411, "length_required",
                       "Send the upload with a Content-Length header (Transfer-Encoding, e.g. "
                       "chunked, is not accepted)."};
  if (head.header("content-encoding"))
    return EdgeRefusal{415, "unsupported_media_type",
                       "Send the photo as it is: compressed request bodies (Content-Encoding) are "
                       "not accepted."};
  if (const auto range = head.header("range"); range && range->find(',') != std::string_view::npos)
    return EdgeRefusal{416, "range_not_satisfiable", "Ask for one range at a time."};
  return std::nullopt;
}

std::string rebuild_request_head(const RequestHead& head) {
  std::string out = head.method + " " + head.target + " " + head.version + "\r\n";
  for (const auto& [name, value] : head.headers)
    if (name != "expect") out += name + ": " + value + "\r\n";
  return out + "\r\n";
}

std::variant<std::string, EdgeRefusal> admit_received_request(std::string_view bytes,
                                                              const HeadLimits& limits,
                                                              const HostPolicy& policy) {
  const EdgeRefusal incomplete{408, "request_timeout", "The request did not arrive in time."};
  const auto head_end = find_head_end(bytes);
  if (auto refusal = check_partial_head(bytes.substr(0, head_end.value_or(bytes.size())), limits))
    return *refusal;
  if (!head_end) return incomplete;
  auto parsed = parse_request_head(bytes.substr(0, *head_end), limits);
  if (auto* refusal = std::get_if<EdgeRefusal>(&parsed)) return *refusal;
  const RequestHead& head = std::get<RequestHead>(parsed);
  if (auto refusal = admit_request(head, policy)) return *refusal;
  const auto expect = head.header("expect");
  if (expect && ascii_lower(*expect) != "100-continue")
    return EdgeRefusal{417, "expectation_failed", "Only Expect: 100-continue is understood."};
  const std::string_view body = bytes.substr(*head_end);
  if (body.size() < head.content_length) return incomplete;
  std::string admitted = rebuild_request_head(head);
  admitted.append(body.substr(0, std::size_t(head.content_length)));
  return admitted;
}

}  // namespace camruler::server
