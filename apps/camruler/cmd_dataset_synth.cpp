// `camruler dataset synth`: writes a YOLO-format dataset for the two-class detector
// (0 A4_Sheet, 1 Object) from the synthetic generator with the paper's augmentations:
// DIR/images/{train,val,test}/NNNNNN.jpg, DIR/labels/{train,val,test}/NNNNNN.txt, DIR/data.yaml.
// See docs/DATASET.md.
#include "command.h"
#include "exit_codes.h"

#include "camruler/media/image_encoding.h"
#include "camruler/synth/yolo_dataset.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace camruler::app {
namespace {

struct DatasetSynthArgs {
  std::string out;
  int count = 100;
  uint64_t seed = 1;
  std::string size = "640x480";
  bool augment_val_test = false;
  std::string kind = "default";
};

bool write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  return bool(f);
}

int run_dataset_synth(const DatasetSynthArgs& a) {
  namespace fs = std::filesystem;
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(a.size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 64 || h < 48 || w > 8192 || h > 8192) {
    std::cerr << "camruler dataset synth: --size must be WIDTHxHEIGHT in pixels (64x48 to "
                 "8192x8192), e.g. 640x480.\n";
    return kExitUsage;
  }
  if (a.count < 1 || a.count > 1000000) {
    std::cerr << "camruler dataset synth: --count must be between 1 and 1000000.\n";
    return kExitUsage;
  }
  synth::YoloDatasetOptions options;
  options.width = w;
  options.height = h;
  options.seed = a.seed;
  options.augment_val_test = a.augment_val_test;
  const auto kind = synth::parse_scene_kind(a.kind);
  if (!kind) {
    std::cerr << "camruler dataset synth: --kind must be default or wide.\n";
    return kExitUsage;
  }
  options.kind = *kind;

  const fs::path root(a.out);
  std::error_code ec;
  for (const char* split : {"train", "val", "test"}) {
    fs::create_directories(root / "images" / split, ec);
    fs::create_directories(root / "labels" / split, ec);
    if (!fs::is_directory(root / "images" / split) || !fs::is_directory(root / "labels" / split)) {
      std::cerr << "camruler dataset synth: cannot create the folders under " << a.out << ".\n";
      return kExitOutput;
    }
  }
  int counts[3] = {0, 0, 0};
  size_t boxes = 0;
  for (int i = 0; i < a.count; ++i) {
    const synth::DatasetSplit split = synth::split_for_index(i);
    const synth::LabelledImage image = synth::yolo_dataset_image(options, i);
    char name[32];
    std::snprintf(name, sizeof name, "%06d", i);
    const fs::path jpg = root / "images" / synth::split_name(split) / (std::string(name) + ".jpg");
    const fs::path txt = root / "labels" / synth::split_name(split) / (std::string(name) + ".txt");
    const bool ok = media::write_image(jpg.string(), image.bgr, {cv::IMWRITE_JPEG_QUALITY, 92});
    if (!ok || !write_text(txt, synth::yolo_label_text(image))) {
      std::cerr << "camruler dataset synth: cannot write " << jpg.string() << " or its label.\n";
      return kExitOutput;
    }
    ++counts[int(split)];
    boxes += image.boxes.size();
  }
  const fs::path absolute_root = fs::absolute(root, ec);
  if (!write_text(root / "data.yaml", synth::yolo_data_yaml(absolute_root.string()))) {
    std::cerr << "camruler dataset synth: cannot write " << (root / "data.yaml").string() << ".\n";
    return kExitOutput;
  }
  std::cout << "wrote " << a.count << " image(s) to " << a.out << ": train " << counts[0]
            << ", val " << counts[1] << ", test " << counts[2] << "; " << boxes << " box(es)\n";
  return kExitOk;
}

RunFn setup_dataset_synth(CLI::App& sub) {
  auto a = std::make_shared<DatasetSynthArgs>();
  sub.add_option("--out", a->out, "Output folder (created if missing)")->required();
  sub.add_option("--count", a->count, "Number of images (80/10/10 train/val/test by index)")
      ->capture_default_str();
  sub.add_option("--seed", a->seed, "Seed of scenes and augmentations")->capture_default_str();
  sub.add_option("--size", a->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  sub.add_flag("--augment-val-test", a->augment_val_test,
               "Augment val/test images too (default: clean renders)");
  sub.add_option("--kind", a->kind, "Scenes: default or wide (docs/SYNTH.md)")
      ->capture_default_str();
  return [a] { return run_dataset_synth(*a); };
}

const bool registered = register_command(
    {"dataset synth",
     "Write a YOLO-format two-class dataset (A4_Sheet, Object) from synthetic scenes",
     &setup_dataset_synth});

}  // namespace
}  // namespace camruler::app
