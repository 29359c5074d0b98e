// `camruler synth`: writes random synthetic scenes with exact ground truth,
// DIR/scene_NNNN.jpg and DIR/scene_NNNN.truth.json (scene i uses seed S + i). See docs/SYNTH.md.
#include "command.h"
#include "exit_codes.h"

#include "camruler/core/reference_spec.h"
#include "camruler/io/scene_truth_json.h"
#include "camruler/media/image_encoding.h"
#include "camruler/synth/scene.h"
#include "camruler/synth/wide_scene.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace camruler::app {
namespace {

struct SynthArgs {
  std::string out;
  int count = 1;
  uint64_t seed = 1;
  std::string size = "1600x1200";
  double tilt_min = 0, tilt_max = 10;
  std::string lighting = "random";
  int boxes = 0;
  bool overhang = false;
  bool distortion = false;
  bool light_table = false;
  std::string reference = "a4";
  int supersample = 2;
  std::string kind = "default";
};

bool write_file(const std::filesystem::path& path, const void* data, size_t size) {
  std::ofstream f(path, std::ios::binary);
  f.write(static_cast<const char*>(data), std::streamsize(size));
  return bool(f);
}

int run_synth(const SynthArgs& a) {
  synth::RandomSceneOptions options;
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(a.size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 64 || h < 48 || w > 20000 || h > 20000) {
    std::cerr << "camruler synth: --size must be WIDTHxHEIGHT in pixels (64x48 to 20000x20000), "
                 "e.g. 1600x1200.\n";
    return kExitUsage;
  }
  options.width = w;
  options.height = h;
  if (a.count < 1 || a.count > 100000) {
    std::cerr << "camruler synth: --count must be between 1 and 100000.\n";
    return kExitUsage;
  }
  if (a.tilt_min < 0 || a.tilt_max > 60 || a.tilt_min > a.tilt_max) {
    std::cerr
        << "camruler synth: tilts must satisfy 0 <= --tilt-min <= --tilt-max <= 60 degrees.\n";
    return kExitUsage;
  }
  options.min_tilt_deg = a.tilt_min;
  options.max_tilt_deg = a.tilt_max;
  if (a.lighting != "random") {
    const auto l = synth::parse_lighting(a.lighting);
    if (!l) {
      std::cerr << "camruler synth: --lighting must be random, controlled, daylight, dim, flash "
                   "or mixed.\n";
      return kExitUsage;
    }
    options.lighting = *l;
  }
  if (a.boxes < 0 || a.boxes > 10) {
    std::cerr << "camruler synth: --boxes must be between 0 and 10.\n";
    return kExitUsage;
  }
  if (a.supersample < 1 || a.supersample > 4) {
    std::cerr << "camruler synth: --supersample must be between 1 and 4.\n";
    return kExitUsage;
  }
  std::string error;
  const auto reference = parse_reference_spec(a.reference, &error);
  if (!reference) {
    std::cerr << "camruler synth: --reference: " << error << "\n";
    return kExitUsage;
  }
  options.reference = *reference;
  options.max_boxes = a.boxes;
  options.allow_overhang = a.overhang;
  options.allow_distortion = a.distortion;
  options.allow_light_table = a.light_table;
  const auto kind = synth::parse_scene_kind(a.kind);
  if (!kind) {
    std::cerr << "camruler synth: --kind must be default, wide, solid or sheet.\n";
    return kExitUsage;
  }

  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (!std::filesystem::is_directory(a.out)) {
    std::cerr << "camruler synth: cannot create the output folder " << a.out << ".\n";
    return kExitOutput;
  }
  for (int i = 0; i < a.count; ++i) {
    synth::SceneSpec spec = synth::scene_of_kind(*kind, options, a.seed + uint64_t(i));
    spec.supersample = a.supersample;
    const synth::RenderedScene scene = synth::render_scene(spec);
    char name[32];
    std::snprintf(name, sizeof name, "scene_%04d", i);
    const std::filesystem::path base = std::filesystem::path(a.out) / name;
    std::vector<uint8_t> jpeg = scene.jpeg;
    if (jpeg.empty()) media::encode_image(".jpg", scene.bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
    nlohmann::json truth = io::scene_truth_to_json(scene.truth);
    truth["seed"] = a.seed + uint64_t(i);
    truth["image"] = std::string(name) + ".jpg";
    const std::string text = truth.dump(2) + "\n";
    if (!write_file(base.string() + ".jpg", jpeg.data(), jpeg.size()) ||
        !write_file(base.string() + ".truth.json", text.data(), text.size())) {
      std::cerr << "camruler synth: cannot write " << base.string() << ".jpg/.truth.json.\n";
      return kExitOutput;
    }
  }
  std::cout << "wrote " << a.count << " scene(s) to " << a.out << "\n";
  return kExitOk;
}

RunFn setup_synth(CLI::App& sub) {
  auto a = std::make_shared<SynthArgs>();
  sub.add_option("--out", a->out, "Output folder (created if missing)")->required();
  sub.add_option("--count", a->count, "Number of scenes")->capture_default_str();
  sub.add_option("--seed", a->seed, "Seed of the first scene; scene i uses seed+i")
      ->capture_default_str();
  sub.add_option("--size", a->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  sub.add_option("--tilt-min", a->tilt_min, "Smallest camera tilt from straight down (degrees)")
      ->capture_default_str();
  sub.add_option("--tilt-max", a->tilt_max, "Largest camera tilt from straight down (degrees)")
      ->capture_default_str();
  sub.add_option("--lighting", a->lighting, "random, controlled, daylight, dim, flash or mixed")
      ->capture_default_str();
  sub.add_option("--boxes", a->boxes, "Up to this many boxes (at least one if > 0)")
      ->capture_default_str();
  sub.add_flag("--overhang", a->overhang, "About one object in three crosses the sheet's edge");
  sub.add_flag("--distortion", a->distortion, "Random lens distortion");
  sub.add_flag("--light-table", a->light_table, "Sometimes a table nearly as bright as paper");
  sub.add_option("--reference", a->reference, "Reference: a4, letter, card, WxH, disc:D")
      ->capture_default_str();
  sub.add_option("--supersample", a->supersample, "Rays per pixel along each axis (1-4)")
      ->capture_default_str();
  sub.add_option("--kind", a->kind,
                 "default, or wide: light and textured tables, coloured light, glare, ID cards, "
                 "pale objects, boxes and cylinders, touching objects, similar coins, objects "
                 "across an edge or a corner; or solid: boxes, standing and lying cylinders "
                 "of many sizes; or sheet: hard sheet conditions (a shadow over a side, cans over two "
                 "corners, an object over a corner and a side, high-ISO grain) (docs/SYNTH.md)")
      ->capture_default_str();
  return [a] { return run_synth(*a); };
}

const bool registered = register_command(
    {"synth", "Write random synthetic scenes (JPEG) with exact ground truth (JSON)", &setup_synth});

}  // namespace
}  // namespace camruler::app
