// The socket side of `camruler serve`, in front of cpp-httplib. One thread waits on every open
// connection at once (poll) and receives each request whole, head and body, under limits of
// size, time and count; only a complete, admitted request is handed to a worker thread, which
// answers it from memory. A client that sends slowly, stalls or never finishes holds no worker,
// so the health check and other clients keep being answered.
//
//   HttpEdge edge(options, HostPolicy("127.0.0.1", port), serve, render, log);
//   edge.start();
//   edge.adopt(accepted_fd);   // from the accept loop; the edge owns and closes the socket
//   edge.stop();               // answers what was handed to workers, drops the rest
//
// Each connection carries one request and is closed after its answer (Connection: close), so
// that every request passes these checks and an idle connection holds nothing.
#pragma once

#include "camruler/server/host_policy.h"
#include "camruler/server/request_head.h"

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

namespace camruler::server {

struct HttpEdgeOptions {
  HeadLimits limits;
  std::chrono::milliseconds head_timeout{10000};  // from connecting to the end of the head
  // The body has body_grace plus its length at min_upload_rate to arrive (a 5 MB photo: 50 s),
  // and must keep that pace on average all along.
  std::chrono::milliseconds body_grace{10000};
  double min_upload_rate = 128 * 1024;             // bytes per second
  std::chrono::milliseconds stall_timeout{20000};  // longest pause between two bytes received
  std::chrono::milliseconds write_timeout{20000};  // longest wait to send the answer
  // After a refusal or an answer, what the client still sends is read and dropped for at most
  // this long before closing, so that it sees the answer instead of a reset connection.
  std::chrono::milliseconds linger{2000};
  int max_connections = 512;            // open at once; beyond: 503
  int max_connections_per_client = 32;  // open at once from one address; beyond: 503
  // Request bytes held at once (whole requests, reserved when their head arrives); a request that
  // does not fit: 503.
  std::size_t max_buffered_bytes = 100u << 20;
  int workers = 14;  // threads answering complete requests
};

// One complete request, received and admitted.
struct ReceivedRequest {
  int fd = -1;          // the connection, non-blocking; the worker writes the answer to it
  std::string bytes;    // head and body, exactly as cpp-httplib is to read them
  std::string peer_ip;  // "127.0.0.1"
  int peer_port = 0;
  std::string local_ip;
  int local_port = 0;
};

// Writes `size` bytes to a non-blocking socket, waiting up to `timeout` for room.
bool write_all(int fd, const char* data, std::size_t size, std::chrono::milliseconds timeout);

class HttpEdge {
 public:
  // Answers one request (on a worker thread), writing the whole response to request.fd.
  using Serve = std::function<void(ReceivedRequest& request)>;
  // The complete HTTP response (status line, headers, body) for a refusal.
  using Render = std::function<std::string(const EdgeRefusal& refusal)>;
  using Log = std::function<void(const std::string& line)>;  // empty: silent

  HttpEdge(HttpEdgeOptions options, HostPolicy policy, Serve serve, Render render, Log log);
  ~HttpEdge();  // stop()
  HttpEdge(const HttpEdge&) = delete;
  HttpEdge& operator=(const HttpEdge&) = delete;

  void start();
  // Takes ownership of an accepted socket (from any thread).
  void adopt(int fd);
  void stop();

  int open_connections() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace camruler::server
