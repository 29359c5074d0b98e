// `camruler eval measure`: accuracy of camruler measure against ground truth. Generated scenes
// (--generate, or a folder written by camruler synth) get the paper-style tables for the plane and
// bbox methods side by side; every set, including folders of an independent renderer's scenes
// (--dataset, schema synth-gt/1), gets the silhouette-matched summary of the eval layer
// (eval/measure_score.h). Scenes are measured in parallel and tallied in their order, so the
// figures do not depend on --jobs.
#include "command.h"
#include "exit_codes.h"

#include "camruler/eval/measure_scene_sources.h"
#include "camruler/eval/measure_score.h"
#include "camruler/eval/measure_tally.h"
#include "camruler/eval/measure_tally_text.h"
#include "camruler/eval/method_tables.h"
#include "camruler/io/image_loader.h"
#include "camruler/io/measure_photo.h"
#include "camruler/io/scene_truth_json.h"
#include "camruler/io/synth_gt_json.h"
#include "camruler/measure/measure_pipeline.h"
#include "camruler/synth/scene.h"
#include "camruler/synth/wide_scene.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <thread>

namespace camruler::app {
namespace {

struct EvalArgs {
  std::string dir;
  std::vector<std::string> datasets;
  int generate = 0;
  uint64_t seed = 1000;
  double tilt_min = 0, tilt_max = 50;
  std::string size = "1600x1200";
  int jobs = 2;
  std::string lighting = "random";
  bool verbose = false;
  bool per_scene = false;
  std::string kind = "default";
};

// One scene measured with both methods.
struct MethodReports {
  measure::MeasureReport report[2];
};

MethodReports measure_both(const cv::Mat& bgr) {
  MethodReports r;
  for (int m = 0; m < 2; ++m) {
    measure::MeasureOptions options;
    options.method = m == 0 ? measure::MeasureMethod::kPlane : measure::MeasureMethod::kBbox;
    r.report[m] = measure::measure_image(bgr, options);
  }
  return r;
}

// Runs task(i) for i in [0, n) on `jobs` threads; each task writes only its own slot.
void for_each_scene(int n, int jobs, const std::function<void(int)>& task) {
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i; (i = next++) < n;) task(i);
  };
  if (jobs > 1) cv::setNumThreads(1);  // parallel over scenes instead of inside each
  std::vector<std::thread> threads;
  for (int t = 1; t < std::min(jobs, n); ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
}

struct ScoredScene {
  eval::TrueScene truth;
  eval::ReportedScene reported;
  eval::SceneScore score;
  std::string skipped;  // why the scene could not be scored (unreadable truth or image)
};

// Per-scene lines (optional), skipped scenes, then the summary.
void print_scored(const std::vector<ScoredScene>& scenes, const std::string& title,
                  bool per_scene) {
  eval::GroupedTally tally;
  if (per_scene) std::printf("\n%s: per scene\n", title.c_str());
  for (const ScoredScene& s : scenes) {
    if (!s.skipped.empty()) {
      std::cerr << "camruler eval measure: skipping " << s.skipped << ".\n";
      continue;
    }
    tally.add(s.truth, s.score);
    if (per_scene) std::fputs(eval::scene_score_text(s.truth, s.reported, s.score).c_str(), stdout);
  }
  std::fputs(eval::tally_summary_text(tally, title).c_str(), stdout);
}

// The NNNN.json files of a synth-gt/1 folder, sorted (index.json and the like left out).
std::vector<std::filesystem::path> truth_files(const std::string& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".json" && !name.empty() && std::isdigit(uint8_t(name[0])))
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

int run_datasets(const EvalArgs& args) {
  int status = kExitOk;
  for (const std::string& dir : args.datasets) {
    const auto files = truth_files(dir);
    if (files.empty()) {
      std::cerr << "camruler eval measure: no NNNN.json ground truth (synth-gt/1) in '" << dir
                << "'.\n";
      status = kExitInput;
      continue;
    }
    std::vector<ScoredScene> scenes(files.size());
    for_each_scene(int(files.size()), args.jobs, [&](int i) {
      ScoredScene& s = scenes[i];
      std::ifstream in(files[i]);
      const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
      std::string error;
      auto truth = io::true_scene_from_synth_gt(j, &error);
      if (!truth) {
        s.skipped = files[i].string() + " (" + error + ")";
        return;
      }
      s.truth = *truth;
      const std::string image = (files[i].parent_path() / s.truth.name).string();
      // What `camruler measure PHOTO` does with its defaults.
      const io::MeasurePhotoOptions defaults;
      const auto measured = io::measure_photo_file(image, defaults);
      if (const auto* e = std::get_if<io::LoadError>(&measured)) {
        s.skipped = image + " (" + e->message + ")";
        return;
      }
      s.reported =
          eval::reported_scene_from_measure(std::get<io::PhotoMeasurement>(measured).report);
      s.score = eval::score_scene(s.truth, s.reported);
    });
    print_scored(scenes, "camruler eval measure --dataset " + dir, args.per_scene);
  }
  return status;
}

// A folder from camruler synth: scene_NNNN.jpg next to scene_NNNN.truth.json, sorted.
std::vector<std::string> synth_images(const std::string& dir) {
  std::vector<std::string> images;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".jpg" && e.path().string().find(".annotated") == std::string::npos)
      images.push_back(e.path().string());
  std::sort(images.begin(), images.end());
  return images;
}

int run_generated(const EvalArgs& args, int w, int h, std::optional<synth::Lighting> lighting,
                  synth::SceneKind kind) {
  std::vector<std::string> images;
  if (!args.dir.empty()) {
    images = synth_images(args.dir);
    if (images.empty()) {
      std::cerr << "camruler eval measure: no scene_*.jpg files in '" << args.dir
                << "'; make some with camruler synth.\n";
      return kExitInput;
    }
  }
  const int n = args.dir.empty() ? args.generate : int(images.size());
  std::vector<synth::SceneTruth> truths(n);
  std::vector<MethodReports> reports(n);
  std::vector<ScoredScene> scenes(n);
  for_each_scene(n, args.jobs, [&](int i) {
    cv::Mat bgr;
    std::string name;
    if (args.dir.empty()) {
      synth::RandomSceneOptions o;
      o.width = w;
      o.height = h;
      o.min_tilt_deg = args.tilt_min;
      o.max_tilt_deg = args.tilt_max;
      o.lighting = lighting;
      auto scene = synth::render_scene(synth::scene_of_kind(kind, o, args.seed + i));
      bgr = scene.bgr;
      truths[i] = scene.truth;
      name = "seed " + std::to_string(args.seed + i);
    } else {
      auto loaded = io::load_image(images[i]);
      const std::string truth_path = images[i].substr(0, images[i].size() - 4) + ".truth.json";
      std::ifstream in(truth_path);
      nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
      auto t = j.is_discarded() ? std::nullopt : io::scene_truth_from_json(j);
      if (!std::holds_alternative<cv::Mat>(loaded) || !t) {
        scenes[i].skipped = images[i] + " (image or truth unreadable)";
        return;
      }
      bgr = std::get<cv::Mat>(loaded);
      truths[i] = *t;
      name = std::filesystem::path(images[i]).filename().string();
    }
    reports[i] = measure_both(bgr);
    scenes[i].truth = eval::true_scene_from_synth(truths[i], name);
    scenes[i].reported = eval::reported_scene_from_measure(reports[i].report[0]);
    scenes[i].score = eval::score_scene(scenes[i].truth, scenes[i].reported);
  });
  eval::MethodTables tables;
  int measured = 0;
  for (int i = 0; i < n; ++i) {
    if (!scenes[i].skipped.empty()) continue;
    ++measured;
    const std::string lines = tables.add(reports[i].report[0], reports[i].report[1], truths[i]);
    if (args.verbose) std::fputs(lines.c_str(), stdout);
  }
  std::fputs(tables.text(measured).c_str(), stdout);
  print_scored(scenes, "Silhouette-matched summary (plane method)", args.per_scene);
  return kExitOk;
}

RunFn setup_eval_measure(CLI::App& sub) {
  auto args = std::make_shared<EvalArgs>();
  sub.add_option("dir", args->dir,
                 "Folder of scene_NNNN.jpg + scene_NNNN.truth.json (from camruler synth)");
  sub.add_option("--dataset", args->datasets,
                 "Folder of NNNN.jpg + NNNN.json ground truth (schema synth-gt/1); repeatable")
      ->delimiter(',');
  sub.add_option("--generate", args->generate, "Instead of a folder: generate N scenes in memory");
  sub.add_option("--seed", args->seed, "First seed for --generate (default 1000)");
  sub.add_option("--tilt-min", args->tilt_min,
                 "Generated camera tilt range, degrees (default 0..50)");
  sub.add_option("--tilt-max", args->tilt_max);
  sub.add_option("--size", args->size, "Generated image size WxH (default 1600x1200)");
  sub.add_option("--lighting", args->lighting,
                 "controlled, daylight, dim, flash, mixed or random (default)");
  sub.add_option("--kind", args->kind,
                 "Generated scenes: default, wide (light tables, coloured light, glare, ID "
                 "cards, pale objects, cylinders, touching objects, coins) or solid (boxes, "
                 "standing and lying cylinders of many sizes; docs/SYNTH.md)");
  sub.add_option("--jobs,-j", args->jobs, "Scenes evaluated in parallel (default 2)");
  sub.add_flag("--per-scene", args->per_scene, "Print one line per scene and per true object");
  sub.add_flag("--verbose,-v", args->verbose, "Print every matched object");
  return [args]() -> int {
    const int sources = !args->dir.empty() + (args->generate > 0) + !args->datasets.empty();
    if (sources != 1) {
      std::cerr << "camruler eval measure: give one of a folder of scenes, --generate N or "
                   "--dataset DIR.\n";
      return kExitUsage;
    }
    if (args->jobs < 1 || args->jobs > 256 || args->generate > 100000) {
      std::cerr << "camruler eval measure: --jobs must be 1..256 and --generate at most 100000.\n";
      return kExitUsage;
    }
    if (!args->datasets.empty()) return run_datasets(*args);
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
    const auto kind = synth::parse_scene_kind(args->kind);
    if (!kind) {
      std::cerr << "camruler eval measure: --kind must be default, wide or solid.\n";
      return kExitUsage;
    }
    return run_generated(*args, w, h, lighting, *kind);
  };
}

const bool registered = register_command(
    {"eval measure", "Accuracy of camruler measure on generated scenes and synth-gt/1 folders",
     &setup_eval_measure});

}  // namespace
}  // namespace camruler::app
