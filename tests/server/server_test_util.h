// Helpers for the server tests: a WebServer on a free loopback port, run on its own thread, and a
// raw-socket client for requests no well-behaved HTTP client would send.
#pragma once

#include "camruler/server/web_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <memory>
#include <string>
#include <thread>

namespace camruler::server::testing {

class RunningServer {
 public:
  RunningServer(ServerOptions options, ServerHandlers handlers) {
    options.host = "127.0.0.1";
    options.port = 0;
    server_ = std::make_unique<WebServer>(std::move(options), std::move(handlers));
    bind_error_ = server_->bind();
    if (!bind_error_) thread_ = std::thread([this] { server_->run(); });
  }
  ~RunningServer() { stop(); }
  void stop() {
    if (server_) server_->stop();
    if (thread_.joinable()) thread_.join();
  }
  bool ok() const { return !bind_error_; }
  int port() const { return server_->port(); }

 private:
  std::unique_ptr<WebServer> server_;
  std::optional<std::string> bind_error_;
  std::thread thread_;
};

// Sends `request` as raw bytes (optionally half-closing), returns everything the server answered
// before closing, or "" when it answered nothing within `timeout_s`.
inline std::string raw_exchange(int port, const std::string& request, bool half_close,
                                int timeout_s = 10) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return "";
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(uint16_t(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return "";
  }
  timeval tv{timeout_s, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  size_t sent = 0;
  while (sent < request.size()) {
    const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server may close early (413): what it answered is still read
    sent += size_t(n);
  }
  if (half_close) ::shutdown(fd, SHUT_WR);
  std::string answer;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    answer.append(buffer, size_t(n));
  }
  ::close(fd);
  return answer;
}

}  // namespace camruler::server::testing
