// `camruler eval measure`: accuracy of camruler measure against ground truth. Generated scenes
// (--generate, or a folder written by camruler synth) get the paper-style tables for the plane and
// bbox methods side by side; every set, including folders of an independent renderer's scenes
// (--dataset, schema synth-gt/1), gets the silhouette-matched summary of the eval layer
// (eval/measure_score.h). Scenes are measured in parallel and tallied in their order, so the
// figures do not depend on --jobs.
#include "command.h"
#include "exit_codes.h"

#include "camruler/eval/measure_evaluation.h"
#include "camruler/io/measure_eval_sources.h"
#include "camruler/synth/scene.h"
#include "camruler/synth/wide_scene.h"

#include <cstdio>
#include <iostream>
#include <memory>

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

void print(const eval::ScoredText& scored) {
  std::fputs(scored.text.c_str(), stdout);
  for (const std::string& why : scored.skipped)
    std::cerr << "camruler eval measure: skipping " << why << ".\n";
}

int run_datasets(const EvalArgs& args) {
  int status = kExitOk;
  for (const std::string& dir : args.datasets) {
    const auto files = io::synth_gt_truth_files(dir);
    if (files.empty()) {
      std::cerr << "camruler eval measure: no NNNN.json ground truth (synth-gt/1) in '" << dir
                << "'.\n";
      status = kExitInput;
      continue;
    }
    std::vector<eval::ScoredScene> scenes(files.size());
    eval::for_each_scene(int(files.size()), args.jobs,
                         [&](int i) { scenes[i] = io::score_synth_gt_scene(files[i]); });
    print(
        eval::scored_scenes_text(scenes, "camruler eval measure --dataset " + dir, args.per_scene));
  }
  return status;
}

int run_generated(const EvalArgs& args, const synth::RandomSceneOptions& generate,
                  synth::SceneKind kind) {
  std::vector<std::string> images;
  if (!args.dir.empty()) {
    images = io::synth_scene_images(args.dir);
    if (images.empty()) {
      std::cerr << "camruler eval measure: no scene_*.jpg files in '" << args.dir
                << "'; make some with camruler synth.\n";
      return kExitInput;
    }
  }
  const int n = args.dir.empty() ? args.generate : int(images.size());
  std::vector<eval::GeneratedSceneResult> results(n);
  eval::for_each_scene(n, args.jobs, [&](int i) {
    if (args.dir.empty()) {
      auto scene = synth::render_scene(synth::scene_of_kind(kind, generate, args.seed + i));
      results[i] = eval::evaluate_generated_scene(
          {scene.bgr, scene.truth, "seed " + std::to_string(args.seed + i)});
    } else if (auto scene = io::load_synth_scene(images[i])) {
      results[i] = eval::evaluate_generated_scene(*scene);
    } else {
      results[i] = eval::skipped_generated_scene(images[i] + " (image or truth unreadable)");
    }
  });
  print(eval::generated_tables_text(results, args.verbose, args.per_scene));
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
                 "standing and lying cylinders of many sizes) or sheet (hard sheet conditions: "
                 "shadow over a side, cans over two corners, grain; docs/SYNTH.md)");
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
      std::cerr << "camruler eval measure: --kind must be default, wide, solid or sheet.\n";
      return kExitUsage;
    }
    synth::RandomSceneOptions generate;
    generate.width = w;
    generate.height = h;
    generate.min_tilt_deg = args->tilt_min;
    generate.max_tilt_deg = args->tilt_max;
    generate.lighting = lighting;
    return run_generated(*args, generate, *kind);
  };
}

const bool registered = register_command(
    {"eval measure", "Accuracy of camruler measure on generated scenes and synth-gt/1 folders",
     &setup_eval_measure});

}  // namespace
}  // namespace camruler::app
