// The request head checks of the edge, on byte strings: every refusal of docs/SECURITY.md and
// the requests that must pass.
#include "camruler/server/request_head.h"

#include <gtest/gtest.h>

namespace camruler::server {
namespace {

const HostPolicy kPolicy("127.0.0.1", 8080);

std::variant<RequestHead, EdgeRefusal> parse(const std::string& head, HeadLimits limits = {}) {
  return parse_request_head(head, limits);
}

// The status a complete head gets: 0 when it is admitted.
int status_of(const std::string& head, HeadLimits limits = {}) {
  auto parsed = parse(head, limits);
  if (auto* refusal = std::get_if<EdgeRefusal>(&parsed)) return refusal->status;
  auto refusal = admit_request(std::get<RequestHead>(parsed), kPolicy);
  return refusal ? refusal->status : 0;
}

const std::string kUpload =
    "POST /api/measure HTTP/1.1\r\nHost: 127.0.0.1:8080\r\nContent-Type: image/jpeg\r\n";

TEST(RequestHead, FindsTheEndOfTheHead) {
  EXPECT_FALSE(find_head_end("GET / HTTP/1.1\r\nHost: a\r\n"));
  EXPECT_EQ(find_head_end("GET / HTTP/1.1\r\n\r\nbody"), 18u);
}

TEST(RequestHead, ParsesMethodTargetVersionAndLowerCaseHeaders) {
  auto parsed = parse(kUpload + "Content-Length: 12\r\nX-Thing:  a b \r\n\r\n");
  ASSERT_TRUE(std::holds_alternative<RequestHead>(parsed));
  const RequestHead& head = std::get<RequestHead>(parsed);
  EXPECT_EQ(head.method, "POST");
  EXPECT_EQ(head.target, "/api/measure");
  EXPECT_EQ(head.version, "HTTP/1.1");
  EXPECT_EQ(head.content_length, 12u);
  EXPECT_EQ(head.header("x-thing"), "a b");
  EXPECT_EQ(head.header("content-type"), "image/jpeg");
  EXPECT_FALSE(head.header("range"));
}

TEST(RequestHead, OrdinaryRequestsAreAdmitted) {
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nHost: 127.0.0.1:8080\r\n\r\n"), 0);
  EXPECT_EQ(status_of("GET /app.js HTTP/1.1\r\nHost: localhost:8080\r\nRange: bytes=0-99\r\n\r\n"),
            0);
  EXPECT_EQ(status_of(kUpload + "Content-Length: 5\r\nOrigin: http://127.0.0.1:8080\r\n\r\n"), 0);
  EXPECT_EQ(status_of("HEAD / HTTP/1.0\r\nHost: [::1]:8080\r\n\r\n"), 0);
}

TEST(RequestHead, BodiesWithoutALengthAreRefused) {
  EXPECT_EQ(status_of(kUpload + "\r\n"), 411);
  EXPECT_EQ(status_of(kUpload + "Transfer-Encoding: chunked\r\n\r\n"), 411);
  EXPECT_EQ(status_of(kUpload + "Content-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n"), 411);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nHost: 127.0.0.1:8080\r\nTransfer-Encoding: x\r\n\r\n"),
            411);
}

TEST(RequestHead, CompressedBodiesAreRefused) {
  EXPECT_EQ(status_of(kUpload + "Content-Length: 5\r\nContent-Encoding: gzip\r\n\r\n"), 415);
  EXPECT_EQ(status_of(kUpload + "Content-Length: 5\r\ncontent-encoding: br\r\n\r\n"), 415);
}

TEST(RequestHead, LengthsMustBeOneNumberUnderTheLimit) {
  HeadLimits limits;
  limits.max_body = 1000;
  EXPECT_EQ(status_of(kUpload + "Content-Length: 1000\r\n\r\n", limits), 0);
  EXPECT_EQ(status_of(kUpload + "Content-Length: 1001\r\n\r\n", limits), 413);
  EXPECT_EQ(status_of(kUpload + "Content-Length: 99999999999999999999999\r\n\r\n", limits), 400);
  EXPECT_EQ(status_of(kUpload + "Content-Length: -1\r\n\r\n", limits), 400);
  EXPECT_EQ(status_of(kUpload + "Content-Length: 5\r\nContent-Length: 5\r\n\r\n", limits), 400);
}

TEST(RequestHead, MoreThanOneRangeIsRefused) {
  std::string ranges = "bytes=0-";
  for (int i = 0; i < 2700; ++i) ranges += ",0-";
  EXPECT_EQ(
      status_of("GET /app.js HTTP/1.1\r\nHost: 127.0.0.1:8080\r\nRange: " + ranges + "\r\n\r\n",
                {.max_head = 1 << 20}),
      416);
  EXPECT_EQ(
      status_of("GET /app.js HTTP/1.1\r\nHost: 127.0.0.1:8080\r\nRange: bytes=0-1,5-9\r\n\r\n"),
      416);
}

TEST(RequestHead, ForeignHostsAndOriginsAreRefused) {
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nHost: attacker.example:8080\r\n\r\n"), 403);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nHost: 127.0.0.1:8080\r\nHost: 127.0.0.1:8080\r\n\r\n"),
            400);
  EXPECT_EQ(status_of(kUpload + "Content-Length: 5\r\nOrigin: http://example.com\r\n\r\n"), 403);
  EXPECT_EQ(status_of(kUpload + "Content-Length: 5\r\nOrigin: null\r\n\r\n"), 403);
  auto parsed = parse(kUpload + "Content-Length: 5\r\nOrigin: http://example.com\r\n\r\n");
  EXPECT_EQ(admit_request(std::get<RequestHead>(parsed), kPolicy)->code, "forbidden_origin");
}

TEST(RequestHead, OverlongLinesAndHeadsAreRefusedWhileArriving) {
  const HeadLimits limits;
  EXPECT_FALSE(check_partial_head("GET /" + std::string(4000, 'a'), limits));
  EXPECT_EQ(check_partial_head("GET /" + std::string(5000, 'a'), limits)->status, 414);
  std::string many = "GET / HTTP/1.1\r\n";
  while (many.size() <= limits.max_head) many += "X-A: b\r\n";
  EXPECT_EQ(check_partial_head(many, limits)->status, 431);
  std::string count = "GET / HTTP/1.1\r\nHost: 127.0.0.1:8080\r\n";
  for (int i = 0; i < 150; ++i) count += "A: b\r\n";
  EXPECT_EQ(status_of(count + "\r\n"), 431);
}

TEST(RequestHead, AmbiguousFramingIsRefused) {
  EXPECT_EQ(check_partial_head("GET / HTTP/1.1\nHost: a\n", {})->status, 400);
  EXPECT_EQ(check_partial_head(std::string("GET /\0 HTTP/1.1", 15), {})->status, 400);
  EXPECT_EQ(check_partial_head("GET /\x1b]0;x\x07 HTTP/1.1", {})->status, 400);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nHost: 127.0.0.1:8080\r\n folded\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nHost : 127.0.0.1:8080\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET  / HTTP/1.1\r\nHost: 127.0.0.1:8080\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET http://x/ HTTP/1.1\r\nHost: 127.0.0.1:8080\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET / HTTP/2.0\r\nHost: 127.0.0.1:8080\r\n\r\n"), 505);
}

}  // namespace
}  // namespace camruler::server
