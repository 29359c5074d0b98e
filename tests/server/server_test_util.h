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

// Everything readable from `fd` until the peer closes (or the socket's receive timeout passes).
inline std::string read_until_closed(int fd) {
  std::string answer;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    answer.append(buffer, size_t(n));
  }
  return answer;
}

// The client side of one loopback connection, open until destroyed: for requests sent in pieces
// and clients that never finish.
class LoopbackConnection {
 public:
  explicit LoopbackConnection(int port, int timeout_s = 20) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(uint16_t(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd_ >= 0 && ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
    timeval tv{timeout_s, 0};
    if (fd_ >= 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~LoopbackConnection() {
    if (fd_ >= 0) ::close(fd_);
  }
  LoopbackConnection(const LoopbackConnection&) = delete;
  LoopbackConnection& operator=(const LoopbackConnection&) = delete;

  bool ok() const { return fd_ >= 0; }
  // Sends all of `bytes`; stops early when the server closes (it may answer first, e.g. 413).
  void send(const std::string& bytes) {
    size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) break;
      sent += size_t(n);
    }
  }
  void half_close() { ::shutdown(fd_, SHUT_WR); }
  // What one receive returns.
  std::string receive_some() {
    char buffer[4096];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    return n > 0 ? std::string(buffer, size_t(n)) : std::string();
  }
  std::string answer() { return read_until_closed(fd_); }

 private:
  int fd_ = -1;
};

// Sends `request` as raw bytes (optionally half-closing), returns everything the server answered
// before closing, or "" when it answered nothing within `timeout_s`.
inline std::string raw_exchange(int port, const std::string& request, bool half_close,
                                int timeout_s = 10) {
  LoopbackConnection connection(port, timeout_s);
  if (!connection.ok()) return "";
  connection.send(request);
  if (half_close) connection.half_close();
  return connection.answer();
}

}  // namespace camruler::server::testing
