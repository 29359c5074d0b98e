#include "camruler/server/web_server.h"

#include "camruler/server/http_edge.h"
#include "camruler/server/log_escape.h"
#include "camruler/server/upload_checks.h"
#include "camruler/server/web_assets.h"

#include <httplib.h>
#include <sys/socket.h>

#include <atomic>
#include <exception>
#include <thread>

namespace camruler::server {
namespace {

const char* kJson = "application/json; charset=utf-8";

std::string dump(const nlohmann::json& body) {
  // Replacement, not an exception, for invalid UTF-8 (every string here is already checked).
  return body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void send(httplib::Response& res, const ApiReply& reply) {
  res.status = reply.status;
  res.set_content(dump(reply.body), kJson);
}

// The code and sentence of the errors that cpp-httplib answers by itself (empty body).
std::pair<std::string, std::string> describe_status(int status, std::size_t max_upload) {
  switch (status) {
    case 400:
      return {"bad_request", "The request could not be read (malformed HTTP or multipart body)."};
    case 404:
      return {"not_found", "No such page or API endpoint; see docs/WEB_API.md."};
    case 405:
      return {"method_not_allowed", "This endpoint does not accept that HTTP method."};
    case 408:
      return {"request_timeout", "The upload stopped arriving; send the whole file again."};
    case 413:
      return {"payload_too_large", "The upload is larger than the limit of " +
                                       std::to_string(max_upload >> 20) +
                                       " MB; send a smaller photo."};
    case 414:
      return {"uri_too_long", "The request address is too long."};
    case 416:
      return {"range_not_satisfiable", "The requested range is not available."};
    case 431:
      return {"headers_too_large", "The request headers are too large."};
    default:
      return {status >= 500 ? "internal_error" : "http_error",
              "The server could not answer this request (HTTP " + std::to_string(status) + ")."};
  }
}

bool starts_with(const std::string& s, std::string_view prefix) {
  return s.size() >= prefix.size() && std::string_view(s).substr(0, prefix.size()) == prefix;
}

const httplib::Headers kSafetyHeaders = {
    {"X-Content-Type-Options", "nosniff"},
    {"Referrer-Policy", "no-referrer"},
    {"X-Frame-Options", "DENY"},
    {"Content-Security-Policy",
     "default-src 'self'; img-src 'self' blob: data:; style-src 'self'; script-src 'self'; "
     "connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'"},
};

const char* reason_phrase(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 403:
      return "Forbidden";
    case 408:
      return "Request Timeout";
    case 411:
      return "Length Required";
    case 413:
      return "Payload Too Large";
    case 414:
      return "URI Too Long";
    case 415:
      return "Unsupported Media Type";
    case 416:
      return "Range Not Satisfiable";
    case 417:
      return "Expectation Failed";
    case 431:
      return "Request Header Fields Too Large";
    case 503:
      return "Service Unavailable";
    case 505:
      return "HTTP Version Not Supported";
    default:
      return "Error";
  }
}

// The whole response to a request the edge refused, in the API's JSON error shape.
std::string render_refusal(const EdgeRefusal& refusal) {
  const std::string body = dump(api_error(refusal.status, refusal.code, refusal.message).body);
  std::string out = "HTTP/1.1 " + std::to_string(refusal.status) + " " +
                    reason_phrase(refusal.status) + "\r\nContent-Type: " + kJson +
                    "\r\nContent-Length: " + std::to_string(body.size()) +
                    "\r\nConnection: close\r\n";
  if (refusal.status == 503) out += "Retry-After: 5\r\n";
  for (const auto& [name, value] : kSafetyHeaders) out += name + ": " + value + "\r\n";
  return out + "\r\n" + body;
}

// cpp-httplib's accept loop passes each socket through the task queue to
// process_and_close_socket(): both are replaced so that the socket goes to the edge at once, on
// the accept thread, and a complete request comes back through answer().
class InlineTaskQueue final : public httplib::TaskQueue {
 public:
  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override {}
};

// One received request as cpp-httplib's stream: read from memory, written to the socket (or,
// with `written`, appended to that string).
class ReceivedStream final : public httplib::Stream {
 public:
  ReceivedStream(const ReceivedRequest& request, std::chrono::milliseconds write_timeout,
                 std::string* written = nullptr)
      : request_(request), write_timeout_(write_timeout), written_(written) {}
  bool is_readable() const override { return read_ < request_.bytes.size(); }
  bool is_writable() const override { return true; }
  ssize_t read(char* ptr, size_t size) override {
    size = std::min(size, request_.bytes.size() - read_);
    std::copy_n(request_.bytes.data() + read_, size, ptr);
    read_ += size;
    return ssize_t(size);
  }
  ssize_t write(const char* ptr, size_t size) override {
    if (written_) {
      written_->append(ptr, size);
      return ssize_t(size);
    }
    return write_all(request_.fd, ptr, size, write_timeout_) ? ssize_t(size) : -1;
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = request_.peer_ip;
    port = request_.peer_port;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = request_.local_ip;
    port = request_.local_port;
  }
  socket_t socket() const override { return request_.fd; }

 private:
  const ReceivedRequest& request_;
  std::chrono::milliseconds write_timeout_;
  std::string* written_;
  std::size_t read_ = 0;
};

class EdgeServer final : public httplib::Server {
 public:
  std::function<void(socket_t)> adopt;  // set before listening

  void answer(ReceivedRequest& request, std::chrono::milliseconds write_timeout) {
    ReceivedStream stream(request, write_timeout);
    bool closed = false;
    process_request(stream, /*close_connection=*/true, closed, nullptr);
  }

  std::string answer_in_memory(const ReceivedRequest& request) {
    std::string response;
    ReceivedStream stream(request, std::chrono::milliseconds(0), &response);
    bool closed = false;
    process_request(stream, /*close_connection=*/true, closed, nullptr);
    return response;
  }

 private:
  bool process_and_close_socket(socket_t sock) override {
    adopt(sock);
    return true;
  }
};

}  // namespace

ApiReply api_error(int status, const std::string& code, const std::string& message) {
  return {status, {{"error", {{"status", status}, {"code", code}, {"message", message}}}}};
}

struct WebServer::Impl {
  ServerOptions options;
  ServerHandlers handlers;
  RequestGate gate;
  EdgeServer http;
  std::unique_ptr<HttpEdge> edge;  // while run() runs
  int bound_port = -1;
  std::atomic<bool> stop_requested{false};
  std::atomic<bool> running{false};  // inside run()

  Impl(ServerOptions o, ServerHandlers h)
      : options(std::move(o)), handlers(std::move(h)), gate(options.gate) {}

  void configure();
  HttpEdgeOptions edge_options() const;
  void serve_asset(const httplib::Request& req, httplib::Response& res);
  void serve_upload(const httplib::Request& req, httplib::Response& res,
                    const UploadHandler& handler, const std::string& unavailable);
  nlohmann::json health() const;
};

nlohmann::json WebServer::Impl::health() const {
  nlohmann::json model = nullptr;
  if (!options.model_name.empty()) model = options.model_name;
  return {{"status", "ok"},
          {"name", "camruler"},
          {"version", CAMRULER_VERSION},
          {"model", model},
          {"measure_schema", "camruler.measure/1"},
          {"endpoints", {{"measure", bool(handlers.measure)}, {"locate", bool(handlers.locate)}}},
          {"limits",
           {{"max_upload_bytes", options.max_upload_bytes},
            {"workers", gate.options().workers},
            {"max_waiting", gate.options().max_waiting},
            {"queue_timeout_s", options.queue_timeout.count()}}},
          {"load", {{"running", gate.running()}, {"waiting", gate.waiting()}}}};
}

void WebServer::Impl::serve_asset(const httplib::Request& req, httplib::Response& res) {
  if (starts_with(req.path, "/api/")) {
    const bool post_only = req.path == "/api/measure" || req.path == "/api/locate";
    if (post_only) {
      res.set_header("Allow", "POST");
      return send(res, api_error(405, "method_not_allowed",
                                 req.path + " takes a POST with an image; see docs/WEB_API.md."));
    }
    return send(
        res, api_error(404, "not_found", "No API endpoint " + req.path + "; see docs/WEB_API.md."));
  }
  // Exact lookup in the compiled-in table: "/../x", "/%2e%2e/x" or "/app.js/" are not names in it.
  const WebAsset* asset = find_web_asset(req.path);
  if (!asset) {
    res.status = 404;
    res.set_content("Not found. The camruler web app is at /\n", "text/plain; charset=utf-8");
    return;
  }
  res.set_header("Cache-Control", "no-cache");
  res.set_content(asset->body.data(), asset->body.size(), std::string(asset->content_type));
}

void WebServer::Impl::serve_upload(const httplib::Request& req, httplib::Response& res,
                                   const UploadHandler& handler, const std::string& unavailable) {
  if (!handler) return send(res, api_error(501, "not_implemented", unavailable));
  Upload upload;
  if (req.is_multipart_form_data()) {
    bool have_image = false;
    for (const auto& [key, part] : req.files) {
      if (key == "image") {
        if (have_image)
          return send(res, api_error(400, "bad_request", "Send one image per request."));
        have_image = true;
        upload.bytes = part.content;
        upload.name = display_name(part.filename);
      } else if (key == "background" && !part.filename.empty()) {
        if (!upload.background.empty())
          return send(res, api_error(400, "bad_request", "Send one background photo."));
        upload.background = part.content;
      } else if (!part.filename.empty()) {
        return send(res, api_error(400, "bad_request",
                                   "Unexpected file field '" + display_name(key) +
                                       "'; the photo goes in the field 'image'."));
      } else {
        if (part.content.size() > 256)
          return send(res, api_error(400, "bad_field",
                                     "The field '" + display_name(key) + "' is too long."));
        upload.fields[key] = part.content;
      }
    }
    if (!have_image)
      return send(res,
                  api_error(400, "missing_image",
                            "No photo in the request: send it as the multipart field 'image'."));
  } else {
    // A raw body (curl --data-binary @photo.jpg -H 'Content-Type: image/jpeg'), options in the
    // query string.
    const std::string type = req.get_header_value("Content-Type");
    if (!starts_with(type, "image/") && !starts_with(type, "application/octet-stream"))
      return send(res,
                  api_error(415, "unsupported_media_type",
                            "Send the photo as multipart/form-data (field 'image') or as a raw "
                            "image body with an image/* Content-Type."));
    upload.bytes = req.body;
    for (const auto& [key, value] : req.params) {
      if (key == "name") {
        upload.name = display_name(value);
      } else {
        if (value.size() > 256)
          return send(res, api_error(400, "bad_field",
                                     "The parameter '" + display_name(key) + "' is too long."));
        upload.fields[key] = value;
      }
    }
    if (upload.name.empty()) upload.name = "upload";
  }
  if (upload.bytes.empty())
    return send(res, api_error(400, "empty_upload", "The uploaded file is empty; choose a photo."));
  auto mime = sniff_image_type(upload.bytes);
  if (!mime)
    return send(res,
                api_error(415, "unsupported_media_type",
                          "The upload is not an image (JPEG, PNG, TIFF, BMP or WebP expected)."));
  upload.mime = *mime;

  RequestGate::Refusal why{};
  auto turn = gate.enter(
      std::chrono::duration_cast<std::chrono::milliseconds>(options.queue_timeout), &why);
  if (!turn) {
    res.set_header("Retry-After", "5");
    return send(res,
                api_error(503, "busy",
                          why == RequestGate::Refusal::kQueueFull
                              ? "The server is busy with other photos; try again in a few seconds."
                              : "The server was busy for too long; try again later."));
  }
  send(res, handler(upload));
}

void WebServer::Impl::configure() {
  http.new_task_queue = [] { return new InlineTaskQueue; };
  http.adopt = [this](socket_t sock) {
    if (edge)
      edge->adopt(sock);
    else
      ::close(sock);
  };
  // The edge has checked the length already; this is a second line of defence.
  http.set_payload_max_length(options.max_upload_bytes);
  http.set_default_headers(kSafetyHeaders);
  const std::size_t max_upload = options.max_upload_bytes;
  // SO_REUSEADDR only: cpp-httplib's default also sets SO_REUSEPORT, which would let a second
  // `camruler serve` share the port silently instead of saying it is taken.
  http.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const void*>(&yes), sizeof yes);
  });

  http.Get("/api/health", [this](const httplib::Request&, httplib::Response& res) {
    send(res, {200, health()});
  });
  http.Post("/api/measure", [this](const httplib::Request& req, httplib::Response& res) {
    serve_upload(req, res, handlers.measure, "Measurement is not available in this build.");
  });
  http.Post("/api/locate", [this](const httplib::Request& req, httplib::Response& res) {
    serve_upload(req, res, handlers.locate, handlers.locate_unavailable);
  });
  http.Post(".*", [](const httplib::Request& req, httplib::Response& res) {
    send(res,
         api_error(404, "not_found", "No API endpoint " + req.path + "; see docs/WEB_API.md."));
  });
  http.Get(".*",
           [this](const httplib::Request& req, httplib::Response& res) { serve_asset(req, res); });

  // Errors that cpp-httplib answers itself (413, malformed requests, unknown methods) get the same
  // JSON shape as ours; responses that already carry a body are left alone.
  http.set_error_handler([max_upload](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    auto [code, message] = describe_status(res.status, max_upload);
    send(res, api_error(res.status, code, message));
  });
  http.set_exception_handler([this](const httplib::Request& req, httplib::Response& res,
                                    std::exception_ptr error) {
    std::string what = "unknown exception";
    try {
      if (error) std::rethrow_exception(error);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    if (options.log)
      options.log("internal error on " + escape_for_log(req.path) + ": " + escape_for_log(what));
    send(res, api_error(500, "internal_error",
                        "The server failed on this request (a bug: please report it)."));
  });
  if (options.log) {
    http.set_logger([log = options.log](const httplib::Request& req, const httplib::Response& res) {
      log(req.remote_addr + " " + escape_for_log(req.method) + " " + escape_for_log(req.path) +
          " " + std::to_string(res.status) + " " + std::to_string(res.body.size()) + "B");
    });
  }
}

WebServer::WebServer(ServerOptions options, ServerHandlers handlers)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(handlers))) {
  impl_->configure();
}

WebServer::~WebServer() {
  stop();
}

std::optional<std::string> WebServer::bind() {
  const ServerOptions& o = impl_->options;
  if (o.port < 0 || o.port > 65535)
    return "the port must be between 0 and 65535, not " + std::to_string(o.port);
  if (o.port == 0) {
    impl_->bound_port = impl_->http.bind_to_any_port(o.host);
    if (impl_->bound_port > 0) return std::nullopt;
  } else if (impl_->http.bind_to_port(o.host, o.port)) {
    impl_->bound_port = o.port;
    return std::nullopt;
  }
  return "cannot listen on " + o.host + ":" + std::to_string(o.port) +
         " (the port is in use, the address is not one of this machine's, or a port below 1024 "
         "needs root); choose another with --port or --host";
}

int WebServer::port() const {
  return impl_->bound_port;
}

std::string WebServer::url() const {
  const std::string& host = impl_->options.host;
  const bool v6 = host.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port()) + "/";
}

HttpEdgeOptions WebServer::Impl::edge_options() const {
  HttpEdgeOptions edge;
  edge.limits.max_body = options.max_upload_bytes;
  edge.head_timeout = options.head_timeout;
  edge.stall_timeout = options.read_timeout;
  edge.write_timeout = options.write_timeout;
  edge.max_connections = options.max_connections;
  edge.max_connections_per_client = options.max_connections_per_client;
  edge.max_buffered_bytes =
      options.max_buffered_bytes > 0 ? options.max_buffered_bytes : 2 * options.max_upload_bytes;
  edge.workers = options.connection_threads > 0
                     ? options.connection_threads
                     : gate.options().workers + gate.options().max_waiting + 2;
  return edge;
}

void WebServer::run() {
  Impl& d = *impl_;
  if (d.bound_port <= 0) return;
  const auto write_timeout =
      std::chrono::duration_cast<std::chrono::milliseconds>(d.options.write_timeout);
  d.edge = std::make_unique<HttpEdge>(
      d.edge_options(), HostPolicy(d.options.host, d.bound_port),
      [&d, write_timeout](ReceivedRequest& request) { d.http.answer(request, write_timeout); },
      render_refusal, d.options.log);
  d.edge->start();
  d.running = true;
  if (!d.stop_requested) d.http.listen_after_bind();
  d.running = false;
  // Answers what was handed to a worker, drops connections still arriving.
  d.edge->stop();
}

std::string WebServer::answer_in_memory(std::string request) {
  return impl_->http.answer_in_memory(
      {-1, std::move(request), "127.0.0.1", 40000, "127.0.0.1", impl_->options.port});
}

void WebServer::stop() {
  impl_->stop_requested = true;
  // httplib's stop() does nothing until its accept loop has started: a stop() that comes while
  // run() is just starting waits for the loop (briefly) so that it is not lost.
  for (int i = 0; i < 2000 && impl_->running && !impl_->http.is_running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  impl_->http.stop();
}

}  // namespace camruler::server
