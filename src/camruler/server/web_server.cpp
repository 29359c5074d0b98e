#include "camruler/server/web_server.h"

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

}  // namespace

ApiReply api_error(int status, const std::string& code, const std::string& message) {
  return {status, {{"error", {{"status", status}, {"code", code}, {"message", message}}}}};
}

struct WebServer::Impl {
  ServerOptions options;
  ServerHandlers handlers;
  RequestGate gate;
  httplib::Server http;
  int bound_port = -1;
  std::atomic<bool> stop_requested{false};
  std::atomic<bool> running{false};  // inside run()

  Impl(ServerOptions o, ServerHandlers h)
      : options(std::move(o)), handlers(std::move(h)), gate(options.gate) {}

  void configure();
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
  const int threads = options.connection_threads > 0
                          ? options.connection_threads
                          : gate.options().workers + gate.options().max_waiting + 2;
  http.new_task_queue = [threads] { return new httplib::ThreadPool(std::size_t(threads)); };
  http.set_payload_max_length(options.max_upload_bytes);
  http.set_read_timeout(options.read_timeout.count());
  http.set_write_timeout(options.write_timeout.count());
  http.set_keep_alive_timeout(5);
  http.set_keep_alive_max_count(100);
  http.set_default_headers({
      {"X-Content-Type-Options", "nosniff"},
      {"Referrer-Policy", "no-referrer"},
      {"X-Frame-Options", "DENY"},
      {"Content-Security-Policy",
       "default-src 'self'; img-src 'self' blob: data:; style-src 'self'; script-src 'self'; "
       "connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'"},
  });
  // A client announcing an oversized body (curl does for large uploads) is told before it sends.
  const std::size_t max_upload = options.max_upload_bytes;
  http.set_expect_100_continue_handler(
      [max_upload](const httplib::Request& req, httplib::Response& res) {
        const std::string length = req.get_header_value("Content-Length");
        const unsigned long long n = std::strtoull(length.c_str(), nullptr, 10);
        if (length.empty() || n <= max_upload) return 100;
        auto [code, message] = describe_status(413, max_upload);
        send(res, api_error(413, code, message));
        return 413;
      });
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
  http.set_exception_handler(
      [this](const httplib::Request& req, httplib::Response& res, std::exception_ptr error) {
        std::string what = "unknown exception";
        try {
          if (error) std::rethrow_exception(error);
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
        }
        if (options.log) options.log("internal error on " + req.path + ": " + what);
        send(res, api_error(500, "internal_error",
                            "The server failed on this request (a bug: please report it)."));
      });
  if (options.log) {
    http.set_logger([log = options.log](const httplib::Request& req, const httplib::Response& res) {
      log(req.remote_addr + " " + req.method + " " + req.path + " " + std::to_string(res.status) +
          " " + std::to_string(res.body.size()) + "B");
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

void WebServer::run() {
  if (impl_->bound_port <= 0) return;
  impl_->running = true;
  if (!impl_->stop_requested) impl_->http.listen_after_bind();
  impl_->running = false;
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
