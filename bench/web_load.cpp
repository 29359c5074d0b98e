// Bounded load test of `camruler serve` on loopback (issue 3): N clients post a generated
// 12-megapixel photo to POST /api/measure until R requests are done, through the same WebServer
// and measure handler as the command, run in this process. Prints the throughput, p50/p95/p99
// latency, failures, and the resident memory before and after the run (after a warm-up, so that
// the allocator's first growth is not counted as a leak).
//
//   camruler_bench_web_load                       # 8 clients, 400 requests, 4000x3000
//   camruler_bench_web_load --clients 4 --requests 40 --size 2000x1500 --workers 2
//
// Not a test: it prints figures. Exit 1 if any request failed.
#include "camruler/media/image_encoding.h"
#include "camruler/server/measure_service.h"
#include "camruler/server/web_server.h"
#include "camruler/synth/scene.h"

#include <httplib.h>
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double rss_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  return 0;
}

struct Args {
  int clients = 8;
  int requests = 400;
  int width = 4000, height = 3000;
  int workers = 0;  // 0: CPU cores, at most 4 (as `camruler serve`)
  int warmup = 0;   // 0: two per client
  uint64_t seed = 102;
};

bool parse(int argc, char** argv, Args& a) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--clients")
      a.clients = std::atoi(v.c_str());
    else if (k == "--requests")
      a.requests = std::atoi(v.c_str());
    else if (k == "--workers")
      a.workers = std::atoi(v.c_str());
    else if (k == "--warmup")
      a.warmup = std::atoi(v.c_str());
    else if (k == "--seed")
      a.seed = std::strtoull(v.c_str(), nullptr, 10);
    else if (k == "--size") {
      if (std::sscanf(v.c_str(), "%dx%d", &a.width, &a.height) != 2) return false;
    } else
      return false;
  }
  if ((argc - 1) % 2) return false;
  return a.clients > 0 && a.requests > 0 && a.width >= 320 && a.height >= 240;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, size_t(p / 100.0 * double(v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parse(argc, argv, a)) {
    std::fprintf(stderr,
                 "usage: %s [--clients N] [--requests N] [--size WxH] [--workers N] "
                 "[--warmup N] [--seed S]\n",
                 argv[0]);
    return 2;
  }
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const int workers = a.workers > 0 ? a.workers : std::min(cores, 4);

  std::printf("rendering a %dx%d scene (seed %llu)...\n", a.width, a.height,
              (unsigned long long)a.seed);
  camruler::synth::RandomSceneOptions scene_options;
  scene_options.width = a.width;
  scene_options.height = a.height;
  camruler::synth::SceneSpec spec = camruler::synth::random_scene(scene_options, a.seed);
  spec.supersample = 1;
  std::string jpeg;
  {
    const camruler::synth::RenderedScene scene = camruler::synth::render_scene(spec);
    std::vector<uchar> bytes;
    camruler::media::encode_image(".jpg", scene.bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, 95});
    jpeg.assign(bytes.begin(), bytes.end());
  }
  malloc_trim(0);

  camruler::server::ServerOptions options;
  options.port = 0;
  options.gate = {.workers = workers, .max_waiting = a.clients};
  options.queue_timeout = std::chrono::seconds(600);
  camruler::server::ServerHandlers handlers;
  handlers.measure = camruler::server::make_measure_handler({});
  camruler::server::WebServer server(options, handlers);
  if (auto error = server.bind()) {
    std::fprintf(stderr, "cannot start the server: %s\n", error->c_str());
    return 1;
  }
  std::thread serving([&] { server.run(); });

  auto post = [&](httplib::Client& client) {
    httplib::MultipartFormDataItems items{{"image", jpeg, "load.jpg", "image/jpeg"}};
    const auto start = Clock::now();
    auto res = client.Post("/api/measure", items);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return std::make_pair(res && res->status == 200 ? 200 : (res ? res->status : -1), ms);
  };
  auto make_client = [&] {
    auto client = std::make_unique<httplib::Client>("127.0.0.1", server.port());
    client->set_read_timeout(600);
    client->set_write_timeout(60);
    client->set_keep_alive(true);
    return client;
  };

  // Warm-up at full concurrency, so that the connection threads and their allocator arenas exist
  // before the "before" figure (glibc keeps freed memory per thread arena).
  const int warmup = a.warmup > 0 ? a.warmup : 2 * a.clients;
  {
    std::atomic<int> left{warmup};
    std::vector<std::thread> threads;
    for (int i = 0; i < a.clients; ++i)
      threads.emplace_back([&] {
        auto c = make_client();
        while (left-- > 0) post(*c);
      });
    for (auto& t : threads) t.join();
  }
  malloc_trim(0);
  const double rss_before = rss_mb();

  std::printf(
      "load: %d clients, %d requests of a %.1f-megapixel JPEG (%.2f MB), %d workers, "
      "%d cores\n",
      a.clients, a.requests, a.width * double(a.height) / 1e6, jpeg.size() / 1048576.0, workers,
      cores);
  std::atomic<int> next{0};
  std::mutex mutex;
  std::vector<double> latencies;
  int failures = 0;
  double rss_peak = rss_before;
  double rss_half = 0;  // at the half-way request: a leak grows from here to the end too
  std::atomic<bool> done{false};
  std::thread sampler([&] {
    while (!done) {
      rss_peak = std::max(rss_peak, rss_mb());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  const auto start = Clock::now();
  std::vector<std::thread> clients;
  for (int c = 0; c < a.clients; ++c)
    clients.emplace_back([&] {
      auto client = make_client();
      while (next++ < a.requests) {
        auto [status, ms] = post(*client);
        std::lock_guard lock(mutex);
        latencies.push_back(ms);
        if (int(latencies.size()) == a.requests / 2) rss_half = rss_mb();
        if (status != 200) {
          ++failures;
          std::fprintf(stderr, "request failed: status %d\n", status);
        }
      }
    });
  for (auto& t : clients) t.join();
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  done = true;
  sampler.join();
  const double rss_after = rss_mb();
  malloc_trim(0);
  const double rss_after_trim = rss_mb();

  server.stop();
  serving.join();

  std::printf("requests: %zu, failed: %d, wall %.1f s\n", latencies.size(), failures, wall_s);
  std::printf("throughput: %.2f requests/s (%.1f megapixels/s)\n", latencies.size() / wall_s,
              latencies.size() * a.width * double(a.height) / 1e6 / wall_s);
  std::printf("latency ms: p50 %.0f  p95 %.0f  p99 %.0f  max %.0f\n", percentile(latencies, 50),
              percentile(latencies, 95), percentile(latencies, 99), percentile(latencies, 100));
  std::printf(
      "memory (RSS, MB): before %.1f  half-way %.1f  peak %.1f  after %.1f  after malloc_trim "
      "%.1f\n  growth: %+.1f MB from before to after malloc_trim, %+.1f MB from half-way to "
      "after\n",
      rss_before, rss_half, rss_peak, rss_after, rss_after_trim, rss_after_trim - rss_before,
      rss_after - rss_half);
  return failures ? 1 : 0;
}
