// `camruler eval measure`: the paper-style accuracy tables over generated scenes with ground
// truth, for the plane and bbox methods side by side.
#include "command.h"
#include "exit_codes.h"

#include "camruler/io/image_loader.h"
#include "camruler/io/scene_truth_json.h"
#include "camruler/measure/measure_pipeline.h"
#include "camruler/synth/scene.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

namespace camruler::app {
namespace {

struct EvalArgs {
  std::string dir;
  int generate = 0;
  uint64_t seed = 1000;
  double tilt_min = 0, tilt_max = 50;
  std::string size = "1600x1200";
  int jobs = 2;
  std::string lighting = "random";
  bool verbose = false;
};
bool g_verbose = false;

// Accumulates absolute and percent errors.
struct Stat {
  double abs_sum = 0, pct_sum = 0;
  int n = 0;
  void add(double measured, double truth) {
    abs_sum += std::abs(measured - truth);
    pct_sum += 100.0 * std::abs(measured - truth) / truth;
    ++n;
  }
  double mae() const { return n ? abs_sum / n : NAN; }
  double mape() const { return n ? pct_sum / n : NAN; }
};

struct Tally {
  std::map<std::string, Stat> by_kind[2];  // method -> kind -> errors
  std::map<std::string, Stat> by_lighting[2];
  std::map<std::string, std::pair<int, int>> sheet_found;  // lighting -> found, total
  Stat tilt_low[2], tilt_high[2];  // flat objects: tilt <= 10, 10 < tilt <= 50
  int objects = 0, objects_found = 0;
  std::mutex mutex;
};

const char* kMethodNames[2] = {"plane", "bbox"};

void evaluate_scene(const cv::Mat& bgr, const synth::SceneTruth& truth, Tally& tally) {
  for (int m = 0; m < 2; ++m) {
    measure::MeasureOptions options;
    options.method = m == 0 ? measure::MeasureMethod::kPlane : measure::MeasureMethod::kBbox;
    const measure::MeasureReport report = measure::measure_image(bgr, options);
    std::lock_guard lock(tally.mutex);
    if (m == 0) {
      auto& f = tally.sheet_found[truth.lighting];
      f.second++;
      f.first += report.ok();
    }
    if (!report.ok()) continue;
    for (const auto& t : truth.objects) {
      if (t.height_mm > 0 || t.overhangs_sheet || !t.fully_visible) continue;  // flat, on the sheet
      if (m == 0) ++tally.objects;
      // Match by image position: the nearest measured centre within a third of the object's size.
      const measure::ObjectMeasurement* best = nullptr;
      double best_d = 1e18;
      for (const auto& o : report.objects) {
        const double d = cv::norm(o.center_in_image - t.center_in_image);
        if (d < best_d) best_d = d, best = &o;
      }
      const double px_per_mm = 1.0 / std::max(report.mm_per_px_at_center, 1e-9);
      if (!best || best_d > 0.33 * t.metrics.width_mm * px_per_mm + 3) continue;
      if (m == 0) ++tally.objects_found;
      if (g_verbose)
        std::printf(
            "%s tilt %5.1f %-10s %-9s length %8.3f (true %8.3f)  width %8.3f (true %8.3f)\n",
            kMethodNames[m], truth.tilt_deg, truth.lighting.c_str(), t.kind.c_str(),
            best->metrics.length_mm, t.metrics.length_mm, best->metrics.width_mm,
            t.metrics.width_mm);
      for (auto [measured, true_v] : {std::pair{best->metrics.length_mm, t.metrics.length_mm},
                                      std::pair{best->metrics.width_mm, t.metrics.width_mm}}) {
        tally.by_kind[m][t.kind].add(measured, true_v);
        tally.by_lighting[m][truth.lighting].add(measured, true_v);
        (truth.tilt_deg <= 10 ? tally.tilt_low[m] : tally.tilt_high[m]).add(measured, true_v);
      }
    }
  }
}

void print_report(const Tally& t, int scenes) {
  std::printf(
      "\ncamruler eval measure: %d scenes, %d flat objects on the sheet, %d matched (plane)\n",
      scenes, t.objects, t.objects_found);
  std::printf("\nLength and width error per object type (flat objects)\n");
  std::printf("  %-12s %6s | %10s %8s | %10s %8s\n", "type", "n", "plane MAE", "plane %",
              "bbox MAE", "bbox %");
  for (const auto& [kind, s] : t.by_kind[0]) {
    const Stat& b = t.by_kind[1].count(kind) ? t.by_kind[1].at(kind) : Stat{};
    std::printf("  %-12s %6d | %7.3f mm %7.2f%% | %7.3f mm %7.2f%%\n", kind.c_str(), s.n, s.mae(),
                s.mape(), b.mae(), b.mape());
  }
  std::printf("\nPer lighting condition\n");
  std::printf("  %-12s %14s | %10s | %10s\n", "lighting", "sheet found", "plane MAE", "bbox MAE");
  int found = 0, total = 0;
  for (const auto& [light, f] : t.sheet_found) {
    found += f.first;
    total += f.second;
    const Stat p = t.by_lighting[0].count(light) ? t.by_lighting[0].at(light) : Stat{};
    const Stat b = t.by_lighting[1].count(light) ? t.by_lighting[1].at(light) : Stat{};
    std::printf("  %-12s %4d/%-4d %5.1f%% | %7.3f mm | %7.3f mm\n", light.c_str(), f.first,
                f.second, 100.0 * f.first / std::max(1, f.second), p.mae(), b.mae());
  }
  std::printf("  %-12s %4d/%-4d %5.1f%%\n", "all", found, total,
              100.0 * found / std::max(1, total));
  std::printf("\nFlat objects by camera tilt (MAE of length and width)\n");
  std::printf("  %-14s | %10s (n) | %10s (n)\n", "tilt", "plane", "bbox");
  std::printf("  %-14s | %7.3f mm (%d) | %7.3f mm (%d)\n", "0-10 deg", t.tilt_low[0].mae(),
              t.tilt_low[0].n, t.tilt_low[1].mae(), t.tilt_low[1].n);
  std::printf("  %-14s | %7.3f mm (%d) | %7.3f mm (%d)\n", "10-50 deg", t.tilt_high[0].mae(),
              t.tilt_high[0].n, t.tilt_high[1].mae(), t.tilt_high[1].n);
}

RunFn setup_eval_measure(CLI::App& sub) {
  auto args = std::make_shared<EvalArgs>();
  sub.add_option("dir", args->dir,
                 "Folder of scene_NNNN.jpg + scene_NNNN.truth.json (from camruler synth)");
  sub.add_option("--generate", args->generate, "Instead of a folder: generate N scenes in memory");
  sub.add_option("--seed", args->seed, "First seed for --generate (default 1000)");
  sub.add_option("--tilt-min", args->tilt_min,
                 "Generated camera tilt range, degrees (default 0..50)");
  sub.add_option("--tilt-max", args->tilt_max);
  sub.add_option("--size", args->size, "Generated image size WxH (default 1600x1200)");
  sub.add_option("--lighting", args->lighting,
                 "controlled, daylight, dim, flash, mixed or random (default)");
  sub.add_option("--jobs,-j", args->jobs, "Scenes evaluated in parallel (default 2)");
  sub.add_flag("--verbose,-v", args->verbose, "Print every matched object");
  return [args]() -> int {
    if (args->dir.empty() == (args->generate <= 0)) {
      std::cerr << "camruler eval measure: give either a folder of scenes or --generate N.\n";
      return kExitUsage;
    }
    int w = 0, h = 0;
    if (std::sscanf(args->size.c_str(), "%dx%d", &w, &h) != 2 || w < 64 || h < 64 || w > 12000 ||
        h > 12000) {
      std::cerr << "camruler eval measure: --size must be WxH, e.g. 1600x1200.\n";
      return kExitUsage;
    }
    std::optional<synth::Lighting> lighting;
    if (args->lighting != "random") {
      lighting = synth::parse_lighting(args->lighting);
      if (!lighting) {
        std::cerr << "camruler eval measure: unknown lighting '" << args->lighting << "'.\n";
        return kExitUsage;
      }
    }
    std::vector<std::string> images;
    if (!args->dir.empty()) {
      std::error_code ec;
      for (const auto& e : std::filesystem::directory_iterator(args->dir, ec))
        if (e.path().extension() == ".jpg" &&
            e.path().string().find(".annotated") == std::string::npos)
          images.push_back(e.path().string());
      if (ec || images.empty()) {
        std::cerr << "camruler eval measure: no scene_*.jpg files in '" << args->dir
                  << "'; make some with camruler synth.\n";
        return kExitInput;
      }
      std::sort(images.begin(), images.end());
    }
    const int n = args->dir.empty() ? args->generate : int(images.size());
    g_verbose = args->verbose;
    Tally tally;
    std::atomic<int> next{0}, failed{0};
    cv::setNumThreads(1);
    auto worker = [&] {
      for (int i; (i = next++) < n;) {
        cv::Mat bgr;
        synth::SceneTruth truth;
        if (args->dir.empty()) {
          synth::RandomSceneOptions o;
          o.width = w;
          o.height = h;
          o.min_tilt_deg = args->tilt_min;
          o.max_tilt_deg = args->tilt_max;
          o.lighting = lighting;
          auto scene = synth::render_scene(synth::random_scene(o, args->seed + i));
          bgr = scene.bgr;
          truth = scene.truth;
        } else {
          auto loaded = io::load_image(images[i]);
          std::string truth_path = images[i].substr(0, images[i].size() - 4) + ".truth.json";
          std::ifstream in(truth_path);
          nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
          auto t = j.is_discarded() ? std::nullopt : io::scene_truth_from_json(j);
          if (!std::holds_alternative<cv::Mat>(loaded) || !t) {
            std::cerr << "camruler eval measure: skipping " << images[i]
                      << " (image or truth unreadable).\n";
            ++failed;
            continue;
          }
          bgr = std::get<cv::Mat>(loaded);
          truth = *t;
        }
        evaluate_scene(bgr, truth, tally);
      }
    };
    std::vector<std::thread> threads;
    for (int t = 1; t < std::max(1, args->jobs); ++t) threads.emplace_back(worker);
    worker();
    for (auto& t : threads) t.join();
    print_report(tally, n - failed);
    return kExitOk;
  };
}

const bool registered = register_command(
    {"eval measure", "Accuracy of camruler measure on generated scenes (both methods)",
     &setup_eval_measure});

}  // namespace
}  // namespace camruler::app
