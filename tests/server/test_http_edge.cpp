// The edge of the real server, over loopback sockets: each request the edge refuses gets its
// JSON error before any body is read and never reaches a handler, and clients that send slowly,
// stall or open many connections do not keep /api/health from answering. Every wait is bounded
// by a socket timeout; no test measures time.
#include "camruler/server/web_server.h"
#include "server_test_util.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <atomic>
#include <mutex>
#include <vector>

namespace camruler::server {
namespace {

using OpenConnection = testing::LoopbackConnection;
using testing::raw_exchange;
using testing::RunningServer;

class HttpEdgeTest : public ::testing::Test {
 protected:
  void start(ServerOptions options = {}) {
    options.log = [this](const std::string& line) {
      std::lock_guard lock(log_mutex_);
      log_ += line + "\n";
    };
    ServerHandlers handlers;
    handlers.measure = [this](const Upload& upload) {
      ++handled_;
      return ApiReply{200, {{"bytes", upload.bytes.size()}}};
    };
    server_ = std::make_unique<RunningServer>(std::move(options), std::move(handlers));
    ASSERT_TRUE(server_->ok());
  }
  int port() const { return server_->port(); }
  std::string host() const { return "Host: 127.0.0.1:" + std::to_string(port()) + "\r\n"; }
  std::string upload_head(const std::string& extra) const {
    return "POST /api/measure HTTP/1.1\r\n" + host() + "Content-Type: image/jpeg\r\n" + extra;
  }
  std::string raw(const std::string& request) { return raw_exchange(port(), request, false); }
  int health_status() {
    httplib::Client client("127.0.0.1", port());
    client.set_read_timeout(20);
    auto res = client.Get("/api/health");
    return res ? res->status : -1;
  }
  std::string log() {
    std::lock_guard lock(log_mutex_);
    return log_;
  }

  std::atomic<int> handled_{0};
  std::mutex log_mutex_;
  std::string log_;
  std::unique_ptr<RunningServer> server_;  // last: stopped before what its handlers write to
};

bool has_status(const std::string& answer, int status) {
  return answer.rfind("HTTP/1.1 " + std::to_string(status) + " ", 0) == 0;
}

TEST_F(HttpEdgeTest, AChunkedUploadIsRefusedBeforeItsBodyIsRead) {
  start();
  OpenConnection c(port());
  ASSERT_TRUE(c.ok());
  // The head and a first chunk; the rest never comes, yet the answer does.
  c.send(upload_head("Transfer-Encoding: chunked\r\n\r\n") + "1000\r\n" + std::string(4096, 'x'));
  const std::string answer = c.answer();
  EXPECT_TRUE(has_status(answer, 411)) << answer;
  EXPECT_NE(answer.find("\"length_required\""), std::string::npos) << answer;
  EXPECT_NE(answer.find("Connection: close"), std::string::npos) << answer;
  EXPECT_EQ(handled_, 0);
}

TEST_F(HttpEdgeTest, CompressedAndUnmeasuredUploadsAreRefused) {
  start();
  const std::string gzip =
      raw(upload_head("Content-Encoding: gzip\r\nContent-Length: 4\r\n\r\n") + "\x1f\x8b\x08\x00");
  EXPECT_TRUE(has_status(gzip, 415)) << gzip;
  const std::string no_length = raw(upload_head("Connection: close\r\n\r\n"));
  EXPECT_TRUE(has_status(no_length, 411)) << no_length;
  EXPECT_NE(no_length.find("\"length_required\""), std::string::npos) << no_length;
  EXPECT_EQ(handled_, 0);
  EXPECT_EQ(health_status(), 200);
}

TEST_F(HttpEdgeTest, OneRangeIsServedAndSeveralAreRefused) {
  start();
  const std::string one = raw("GET /app.js HTTP/1.1\r\n" + host() + "Range: bytes=0-9\r\n\r\n");
  EXPECT_TRUE(has_status(one, 206)) << one;
  EXPECT_NE(one.find("Content-Length: 10\r\n"), std::string::npos) << one;
  std::string ranges = "bytes=0-";
  for (int i = 0; i < 2700; ++i) ranges += ",0-";
  // 2700 ranges: refused without building anything.
  const std::string many =
      raw("GET /app.js HTTP/1.1\r\n" + host() + "Range: " + ranges + "\r\n\r\n");
  EXPECT_TRUE(has_status(many, 416)) << many.substr(0, 200);
  const std::string two =
      raw("GET /app.js HTTP/1.1\r\n" + host() + "Range: bytes=0-1,0-1,0-1\r\n\r\n");
  EXPECT_TRUE(has_status(two, 416)) << two;
}

TEST_F(HttpEdgeTest, OverlongRequestLinesAndHeadsAreRefusedWhileArriving) {
  start();
  OpenConnection line(port());
  ASSERT_TRUE(line.ok());
  line.send("GET /" + std::string(8000, 'a'));  // no newline, and it never ends
  const std::string long_line = line.answer();
  EXPECT_TRUE(has_status(long_line, 414)) << long_line;
  OpenConnection head(port());
  ASSERT_TRUE(head.ok());
  std::string headers = "GET / HTTP/1.1\r\n" + host();
  while (headers.size() < 20000) headers += "X-Filler: " + std::string(100, 'b') + "\r\n";
  head.send(headers);
  const std::string long_head = head.answer();
  EXPECT_TRUE(has_status(long_head, 431)) << long_head;
  EXPECT_EQ(health_status(), 200);
}

TEST_F(HttpEdgeTest, OtherPagesAndReboundNamesAreRefused) {
  start();
  const std::string body = "\xFF\xD8\xFF\xE0";
  const std::string origin =
      raw(upload_head("Origin: http://example.com\r\nContent-Length: 4\r\n\r\n") + body);
  EXPECT_TRUE(has_status(origin, 403)) << origin;
  EXPECT_NE(origin.find("\"forbidden_origin\""), std::string::npos) << origin;
  const std::string rebound = raw(
      "GET /api/health HTTP/1.1\r\nHost: attacker.example:" + std::to_string(port()) + "\r\n\r\n");
  EXPECT_TRUE(has_status(rebound, 403)) << rebound;
  EXPECT_NE(rebound.find("\"forbidden_host\""), std::string::npos) << rebound;
  EXPECT_EQ(handled_, 0);
  // The page itself (same origin) is served.
  const std::string own = raw(upload_head("Origin: http://127.0.0.1:" + std::to_string(port()) +
                                          "\r\nContent-Length: 4\r\n\r\n") +
                              body);
  EXPECT_TRUE(has_status(own, 200)) << own;
  EXPECT_EQ(handled_, 1);
}

TEST_F(HttpEdgeTest, SlowClientsHoldNoWorkerAndTimeOut) {
  ServerOptions options;
  options.gate = {.workers = 1, .max_waiting = 1};  // 4 threads answer requests
  options.head_timeout = std::chrono::seconds(2);
  start(options);
  std::vector<std::unique_ptr<OpenConnection>> slow;
  for (int i = 0; i < 14; ++i) {
    slow.push_back(std::make_unique<OpenConnection>(port()));
    ASSERT_TRUE(slow.back()->ok());
    slow.back()->send("GET /api/health HTTP/1.1\r\nHo");
  }
  // A stalled body, too.
  OpenConnection body(port());
  body.send(upload_head("Content-Length: 1000\r\n\r\n") + "\xFF\xD8");
  for (int i = 0; i < 5; ++i) EXPECT_EQ(health_status(), 200) << "health check " << i;
  for (auto& c : slow) {
    const std::string answer = c->answer();
    EXPECT_TRUE(has_status(answer, 408)) << answer;
  }
  EXPECT_EQ(handled_, 0);
}

TEST_F(HttpEdgeTest, ConnectionsPerClientAreCapped) {
  ServerOptions options;
  options.max_connections_per_client = 3;
  start(options);
  std::vector<std::unique_ptr<OpenConnection>> held;
  for (int i = 0; i < 3; ++i) {
    held.push_back(std::make_unique<OpenConnection>(port()));
    held.back()->send("GET / HTTP/1.1\r\n");
  }
  // Sent whole, so that the answer cannot be a timeout.
  const std::string fourth = raw("GET /api/health HTTP/1.1\r\n" + host() + "\r\n");
  EXPECT_TRUE(has_status(fourth, 503)) << fourth;
  EXPECT_NE(fourth.find("Retry-After: 5"), std::string::npos) << fourth;
  held.clear();
  int status = 0;
  for (int i = 0; i < 200 && status != 200; ++i) {
    status = health_status();
    if (status != 200) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(status, 200);
}

TEST_F(HttpEdgeTest, RequestsBeyondTheMemoryBudgetAreBusy) {
  ServerOptions options;
  options.max_buffered_bytes = 4096;
  start(options);
  OpenConnection held(port());  // reserves 3000 bytes and sends none of them
  held.send(upload_head("Content-Length: 3000\r\n\r\n"));
  // Sent whole: its only possible answer is the refusal.
  const std::string second =
      raw(upload_head("Content-Length: 3000\r\n\r\n") + std::string(3000, 'x'));
  EXPECT_TRUE(has_status(second, 503)) << second;
  EXPECT_NE(second.find("\"busy\""), std::string::npos) << second;
  EXPECT_EQ(health_status(), 200);  // no body: fits
  EXPECT_EQ(handled_, 0);
}

TEST_F(HttpEdgeTest, ExpectContinueGetsTheGoAheadOnce) {
  start();
  OpenConnection c(port());
  ASSERT_TRUE(c.ok());
  c.send(upload_head("Content-Length: 4\r\nExpect: 100-continue\r\n\r\n"));
  EXPECT_EQ(c.receive_some(), "HTTP/1.1 100 Continue\r\n\r\n");
  c.send("\xFF\xD8\xFF\xE0");
  const std::string answer = c.answer();
  EXPECT_TRUE(has_status(answer, 200)) << answer;
  EXPECT_EQ(answer.find("100 Continue"), std::string::npos) << answer;
  EXPECT_EQ(handled_, 1);
}

TEST_F(HttpEdgeTest, TheLogShowsControlCharactersAsEscapes) {
  start();
  const std::string answer =
      raw("GET /%1b]0;x%07%0a HTTP/1.1\r\n" + host() + "Connection: close\r\n\r\n");
  EXPECT_TRUE(has_status(answer, 404)) << answer;
  const std::string logged = log();
  EXPECT_NE(logged.find("/\\x1b]0;x\\x07\\x0a 404"), std::string::npos) << logged;
  EXPECT_EQ(logged.find('\x1b'), std::string::npos);
  EXPECT_EQ(logged.find('\x07'), std::string::npos);
}

}  // namespace
}  // namespace camruler::server
