// `camruler serve`: the web app and JSON API (docs/WEB_APP.md, docs/WEB_API.md) on a local port.
#include "command.h"
#include "exit_codes.h"

#include "camruler/detect/serialized_detector.h"
#include "camruler/detect/yolo_detector.h"
#include "camruler/io/plane_calibration_io.h"
#include "camruler/server/locate_service.h"
#include "camruler/server/measure_service.h"
#include "camruler/server/web_server.h"

#include <pthread.h>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

namespace camruler::app {
namespace {

struct ServeArgs {
  std::string host = "127.0.0.1";
  int port = 8080;
  std::string model;
  std::string plane_file;
  double max_upload_mb = 50;
  int workers = 0;
  int queue = 8;
  bool quiet = false;
};

RunFn setup_serve(CLI::App& sub) {
  auto args = std::make_shared<ServeArgs>();
  sub.add_option("--host", args->host,
                 "Address to listen on (default 127.0.0.1: this computer only; 0.0.0.0 lets "
                 "phones on the same network in)");
  sub.add_option("--port,-p", args->port, "TCP port (default 8080; 0: any free port)");
  sub.add_option("--model", args->model, "YOLO ONNX model for object detection (optional)");
  sub.add_option("--plane", args->plane_file,
                 "Work-plane calibration (from `camruler plane calibrate`): enables POST "
                 "/api/locate");
  sub.add_option("--max-upload-mb", args->max_upload_mb,
                 "Largest accepted upload in MB (default 50)");
  sub.add_option("--workers", args->workers,
                 "Photos measured at once (default: the number of CPU cores, at most 4)");
  sub.add_option("--queue", args->queue, "Requests waiting for a worker before 503 (default 8)");
  sub.add_flag("--quiet,-q", args->quiet, "Do not log each request");
  return [args]() -> int {
    if (args->port < 0 || args->port > 65535) {
      std::cerr << "camruler serve: --port must be between 0 and 65535.\n";
      return kExitUsage;
    }
    if (!(args->max_upload_mb >= 1 && args->max_upload_mb <= 1024)) {
      std::cerr << "camruler serve: --max-upload-mb must be between 1 and 1024.\n";
      return kExitUsage;
    }
    if (args->workers < 0 || args->workers > 64 || args->queue < 0 || args->queue > 1024) {
      std::cerr << "camruler serve: --workers must be 0..64 and --queue 0..1024.\n";
      return kExitUsage;
    }
    std::unique_ptr<detect::YoloDetector> model;
    // The one network of the process, shared by every endpoint and worker behind one lock: an
    // OpenCV DNN network must not run on two threads at once.
    std::unique_ptr<detect::SerializedDetector> detector;
    if (!args->model.empty()) {
      detect::YoloOptions yolo;
      yolo.model_path = args->model;
      std::string error;
      model = detect::YoloDetector::create(yolo, &error);
      if (!model) {
        std::cerr << "camruler serve: " << error << "\n";
        return kExitModel;
      }
      detector = std::make_unique<detect::SerializedDetector>(*model);
    }

    server::ServerOptions options;
    options.host = args->host;
    options.port = args->port;
    options.max_upload_bytes = std::size_t(args->max_upload_mb * 1024 * 1024);
    const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
    options.gate.workers = args->workers > 0 ? args->workers : std::min(cores, 4);
    options.gate.max_waiting = args->queue;
    if (detector) options.model_name = std::filesystem::path(args->model).filename().string();
    auto log_mutex = std::make_shared<std::mutex>();
    if (!args->quiet) {
      options.log = [log_mutex](const std::string& line) {
        std::lock_guard lock(*log_mutex);
        std::cerr << line << "\n";
      };
    }
    server::ServerHandlers handlers;
    handlers.measure = server::make_measure_handler({.detector = detector.get()});
    if (!args->plane_file.empty()) {
      auto read = io::read_plane_calibration(args->plane_file);
      if (const std::string* error = read ? nullptr : &read.error().message) {
        std::cerr << "camruler serve: " << *error << ".\n";
        return kExitInput;
      }
      server::LocateServiceOptions locate;
      locate.calibration = std::get<plane::PlaneCalibration>(std::move(read));
      locate.detector = detector.get();
      handlers.locate = server::make_locate_handler(std::move(locate));
    }
    handlers.locate_unavailable =
        "No work-plane calibration is loaded: start the server with --plane FILE (made by "
        "`camruler plane calibrate`) to locate objects.";

    // Ctrl-C and SIGTERM are taken by a thread that waits for them (sigwait), so that stopping
    // the server happens in ordinary code, not in a signal handler. They are blocked before any
    // server thread starts, so every thread inherits the mask.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);

    server::WebServer web(options, handlers);
    if (auto error = web.bind()) {
      std::cerr << "camruler serve: " << *error << ".\n";
      return kExitUsage;
    }
    std::cout << "camruler web app: open " << web.url() << " in a browser (Ctrl-C stops)"
              << std::endl;
    if (args->host == "0.0.0.0" || args->host == "::")
      std::cout << "  listening on all network interfaces: other devices use this computer's "
                   "address with port "
                << web.port() << std::endl;

    std::thread waiter([&] {
      int received = 0;
      sigwait(&signals, &received);
      if (received == SIGINT || received == SIGTERM) web.stop();
    });
    web.run();
    // run() also returns if listening fails; wake the waiter so that it can be joined.
    pthread_kill(waiter.native_handle(), SIGTERM);
    waiter.join();
    std::cout << "camruler serve: stopped" << std::endl;
    return int(kExitOk);
  };
}

const bool registered = register_command(
    {"serve", "Serve the web app and JSON API (measure photos from a browser)", &setup_serve});

}  // namespace
}  // namespace camruler::app
