// YOLOv8n detection speed on this machine: preprocessing, inference and postprocessing at 320,
// 480 and 640, one image per call and batched, then the same work done with OpenCV's Python
// binding (bench/detect_baseline.py, Debian's python3-opencv) in the same run, as a ratio.
//
//   camruler_bench_detect [--benchmark_filter=...] [--compare_repeats=N] [--compare_rounds=R]
//                         [--compare_only]
//
// Needs ../shared/models/yolov8n-coco-opset12.onnx and ../shared/data/bus.jpg (skips with a
// message when they are absent). The comparison alternates R rounds of N runs of each and reports
// medians and bests (the least disturbed run: this machine is shared); ratio = camruler / Python
// end to end (below 1: camruler is faster).
#include "camruler/detect/yolo_detector.h"
#include "camruler/media/image_decoding.h"

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

namespace {

namespace fs = std::filesystem;
using camruler::detect::YoloDetector;
using camruler::detect::YoloOptions;

const fs::path kBenchDir = fs::path(__FILE__).parent_path();
const fs::path kShared = kBenchDir.parent_path().parent_path() / "shared";
const fs::path kModel = kShared / "models" / "yolov8n-coco-opset12.onnx";
const fs::path kImage = kShared / "data" / "bus.jpg";

const cv::Mat& bus() {
  static const cv::Mat image = camruler::media::read_image(kImage.string());
  return image;
}

YoloDetector& detector(int size, int batch = 1) {
  static std::map<std::pair<int, int>, std::unique_ptr<YoloDetector>> cache;
  auto& d = cache[{size, batch}];
  if (!d) {
    YoloOptions o;
    o.model_path = kModel.string();
    o.input_size = size;
    o.max_batch = batch;
    std::string error;
    d = YoloDetector::create(o, &error);
    if (!d) {
      std::cerr << "camruler_bench_detect: " << error << "\n";
      std::exit(1);
    }
  }
  return *d;
}

void report_stages(benchmark::State& state, double pre, double fwd, double post, int images) {
  const double n = double(state.iterations()) * images;
  state.counters["pre_ms"] = pre / n;
  state.counters["forward_ms"] = fwd / n;
  state.counters["post_ms"] = post / n;
  state.counters["images/s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
}

// One image per call, end to end (letterbox .. boxes in image pixels).
void BM_Detect(benchmark::State& state) {
  YoloDetector& d = detector(int(state.range(0)));
  double pre = 0, fwd = 0, post = 0;
  std::size_t found = 0;
  for (auto _ : state) {
    found = d.detect(bus()).size();
    benchmark::DoNotOptimize(found);
    pre += d.last_timings().preprocess_ms;
    fwd += d.last_timings().forward_ms;
    post += d.last_timings().postprocess_ms;
  }
  report_stages(state, pre, fwd, post, 1);
  state.counters["detections"] = double(found);
}

// Four images per forward pass; counters are per image.
void BM_DetectBatch4(benchmark::State& state) {
  YoloDetector& d = detector(int(state.range(0)), 4);
  const std::vector<cv::Mat> images(4, bus());
  double pre = 0, fwd = 0, post = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(d.detect_batch(images));
    pre += d.last_timings().preprocess_ms;
    fwd += d.last_timings().forward_ms;
    post += d.last_timings().postprocess_ms;
  }
  report_stages(state, pre, fwd, post, 4);
}

BENCHMARK(BM_Detect)->Arg(320)->Arg(480)->Arg(640)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_DetectBatch4)->Arg(320)->Arg(480)->Arg(640)->Unit(benchmark::kMillisecond)->MinTime(2);

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

struct Stages {
  double pre = 0, fwd = 0, post = 0, total = 0;
};

// Medians and minima (the least disturbed run on a shared machine) of the stages.
struct Runs {
  std::vector<double> pre, fwd, post, total;
  Stages medians() const { return {median(pre), median(fwd), median(post), median(total)}; }
  Stages minima() const {
    auto lo = [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); };
    return {lo(pre), lo(fwd), lo(post), lo(total)};
  }
};

void camruler_runs(int size, int repeats, Runs* runs) {
  YoloDetector& d = detector(size);
  d.detect(bus());  // warm-up
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    d.detect(bus());
    runs->total.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    runs->pre.push_back(d.last_timings().preprocess_ms);
    runs->fwd.push_back(d.last_timings().forward_ms);
    runs->post.push_back(d.last_timings().postprocess_ms);
  }
}

// One Python process: its median and minimum stages are appended as two samples each.
bool python_runs(int size, int repeats, const fs::path& cut_model, Runs* med, Runs* low) {
  const std::string command = "/usr/bin/python3 '" + (kBenchDir / "detect_baseline.py").string() +
                              "' '" + cut_model.string() + "' '" + kImage.string() + "' " +
                              std::to_string(size) + " " + std::to_string(repeats) + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return false;
  std::string text;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) text += buffer;
  if (pclose(pipe) != 0) {
    std::cerr << "Python baseline failed (is python3-opencv installed?):\n" << text << "\n";
    return false;
  }
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) return false;
  med->pre.push_back(j["preprocess_ms"]);
  med->fwd.push_back(j["forward_ms"]);
  med->post.push_back(j["postprocess_ms"]);
  med->total.push_back(j["total_ms"]);
  low->pre.push_back(j["min_preprocess_ms"]);
  low->fwd.push_back(j["min_forward_ms"]);
  low->post.push_back(j["min_postprocess_ms"]);
  low->total.push_back(j["min_total_ms"]);
  return true;
}

void print_row(const char* what, int size, const Stages& c, const std::optional<Stages>& p) {
  std::printf("%5d %-6s | %6.1f %6.1f %6.1f %6.1f |", size, what, c.pre, c.fwd, c.post, c.total);
  if (p) {
    std::printf(" %6.1f %6.1f %6.1f %6.1f | %6.2f\n", p->pre, p->fwd, p->post, p->total,
                c.total / p->total);
  } else {
    std::printf(" (no Python baseline)\n");
  }
}

void compare_with_python(int repeats, int rounds) {
  std::printf("\nYOLOv8n on bus.jpg (554x740), %d OpenCV threads, %d rounds of %d runs each, ms\n",
              cv::getNumThreads(), rounds, repeats);
  std::printf("%12s | %27s | %27s | %6s\n", "", "camruler (C++)", "OpenCV Python + numpy", "ratio");
  std::printf("%5s %-6s | %6s %6s %6s %6s | %6s %6s %6s %6s | %6s\n", "size", "", "pre", "fwd",
              "post", "total", "pre", "fwd", "post", "total", "C/Py");
  for (int size : {320, 480, 640}) {
    YoloOptions o;
    o.model_path = kModel.string();
    o.input_size = size;
    std::string error;
    const auto cut = YoloDetector::rewritten_model(o, &error);
    const fs::path cut_path =
        fs::temp_directory_path() / ("camruler_bench_cut" + std::to_string(size) + ".onnx");
    std::ofstream(cut_path, std::ios::binary)
        .write(reinterpret_cast<const char*>(cut->data()), std::streamsize(cut->size()));
    // Alternate the two so that load on a shared machine hits both alike.
    Runs c, p_med, p_min;
    bool python_ok = true;
    for (int r = 0; r < rounds; ++r) {
      camruler_runs(size, repeats, &c);
      python_ok = python_ok && python_runs(size, repeats, cut_path, &p_med, &p_min);
    }
    fs::remove(cut_path);
    print_row("median", size, c.medians(),
              python_ok ? std::optional(p_med.medians()) : std::nullopt);
    print_row("best", size, c.minima(), python_ok ? std::optional(p_min.minima()) : std::nullopt);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 10, rounds = 3;
  bool compare_only = false;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--compare_repeats=", 0) == 0) {
      repeats = std::max(1, std::stoi(arg.substr(18)));
    } else if (arg.rfind("--compare_rounds=", 0) == 0) {
      rounds = std::max(1, std::stoi(arg.substr(17)));
    } else if (arg == "--compare_only") {
      compare_only = true;
    } else {
      rest.push_back(argv[i]);
    }
  }
  if (!fs::exists(kModel) || !fs::exists(kImage)) {
    std::cout << "camruler_bench_detect: " << kModel << " or " << kImage
              << " is absent; nothing to measure.\n";
    return 0;
  }
  int rest_argc = int(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  if (!compare_only) benchmark::RunSpecifiedBenchmarks();
  compare_with_python(repeats, rounds);
  benchmark::Shutdown();
  return 0;
}
