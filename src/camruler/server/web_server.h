// The HTTP server of `camruler serve`: the embedded web app and the JSON API of docs/WEB_API.md,
// over cpp-httplib. It owns the HTTP concerns (routes, limits, upload checks, the bounded worker
// pool, timeouts, JSON errors); what a measurement is comes in as handlers, so the same server
// runs the real pipeline (measure_service.h) or a stand-in in tests. Every request is received
// whole and checked by the edge (http_edge.h: sizes, framing, Host and Origin, time, connections
// per client) before cpp-httplib parses it; docs/SECURITY.md says what that promises.
//
//   ServerHandlers handlers{.measure = make_measure_handler({})};
//   WebServer server({.host = "127.0.0.1", .port = 8080}, handlers);
//   if (auto error = server.bind()) fail(*error);
//   std::thread t([&] { server.run(); });   // ... server.stop(); t.join();
#pragma once

#include "camruler/server/request_gate.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

namespace camruler::server {

struct ServerOptions {
  std::string host = "127.0.0.1";            // loopback unless the user opens it up
  int port = 8080;                           // 0: a free port chosen by the system
  std::size_t max_upload_bytes = 50u << 20;  // whole request body; beyond it: 413
  RequestGateOptions gate;                   // measurements at once, and queued behind them
  std::chrono::seconds queue_timeout{120};   // longest wait for a worker; then 503
  std::chrono::seconds read_timeout{20};     // longest pause between two bytes received; then 408
  std::chrono::seconds write_timeout{20};
  std::chrono::seconds head_timeout{10};  // request line and headers, from connecting; then 408
  int connection_threads = 0;           // answering complete requests; 0: workers + max_waiting + 2
  int max_connections = 512;            // open at once; beyond: 503
  int max_connections_per_client = 32;  // open at once from one address; beyond: 503
  std::size_t max_buffered_bytes = 0;   // requests held in memory at once; 0: 2 uploads
  std::string model_name;               // shown by /api/health; empty: no model
  std::function<void(const std::string&)> log;  // one line per request; empty: silent
};

// An image upload that passed the HTTP-level checks.
struct Upload {
  std::string bytes;                          // the file, a known image type (sniffed)
  std::string mime;                           // "image/jpeg", ... from the bytes
  std::string name;                           // display_name() of the client's file name
  std::map<std::string, std::string> fields;  // the other form fields (or query parameters)
  std::string background;  // multipart field 'background': a second photo (POST /api/locate)
};

struct ApiReply {
  int status = 200;
  nlohmann::json body;
};

// {"error": {"status": 400, "code": "bad_field", "message": "..."}}.
ApiReply api_error(int status, const std::string& code, const std::string& message);

using UploadHandler = std::function<ApiReply(const Upload&)>;

struct ServerHandlers {
  UploadHandler measure;  // POST /api/measure; empty: 501
  UploadHandler locate;   // POST /api/locate; empty: 501
  std::string locate_unavailable = "work-plane localization is not available in this build";
};

class WebServer {
 public:
  WebServer(ServerOptions options, ServerHandlers handlers);
  ~WebServer();  // stops the server if it runs
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  // Binds options.host:options.port. On failure returns a sentence for the user.
  std::optional<std::string> bind();
  int port() const;         // the bound port (useful with port 0)
  std::string url() const;  // "http://127.0.0.1:8080/"
  // Serves until stop(); returns once the requests in flight have been answered.
  void run();
  // From any thread (not from a signal handler: use a thread that waits for the signal).
  void stop();
  // Answers one complete request, as a worker does once the edge has admitted it (http_edge.h),
  // and returns the whole response; no socket and no bind() needed. For the fuzz harness and
  // tests, which drive the routes and upload parsing in process.
  std::string answer_in_memory(std::string request);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace camruler::server
