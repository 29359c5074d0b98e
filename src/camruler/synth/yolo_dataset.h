// YOLO-format training data for the two-class detector (0 A4_Sheet, 1 Object): labelled images
// from the synthetic generator plus the paper's augmentations, as pure functions (no file I/O;
// `camruler dataset synth` writes the files). Boxes are axis-aligned, in pixels of their image.
//
//   camruler::synth::YoloDatasetOptions options;  // 640x480, seed 1
//   camruler::synth::LabelledImage image = camruler::synth::yolo_dataset_image(options, 7);
//   std::string label_file = camruler::synth::yolo_label_text(image);
#pragma once

#include "camruler/synth/wide_scene.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace camruler::synth {

struct RenderedScene;

inline constexpr int kYoloClassSheet = 0;   // "A4_Sheet"
inline constexpr int kYoloClassObject = 1;  // "Object"

struct LabelledBox {
  int class_id = kYoloClassObject;
  cv::Rect2d box_in_image;  // pixels
};

struct LabelledImage {
  cv::Mat bgr;  // CV_8UC3
  std::vector<LabelledBox> boxes;
};

// Sheets (box around their four corners) and objects of a rendered scene, clipped to the image;
// a box less than half inside the image is dropped.
LabelledImage labelled_from_scene(const RenderedScene& scene);

// Keeps the part of each box inside `bounds`; drops a box when less than half of its area is
// inside (so a label never describes an object mostly cut off).
std::vector<LabelledBox> clip_boxes(const std::vector<LabelledBox>& boxes,
                                    const cv::Rect2d& bounds);

// Mirror left-right; boxes map exactly (x' = width - x - w).
LabelledImage flip_horizontal(const LabelledImage& image);
// Rotation about the image centre by `degrees` (counter-clockwise, same size, grey border); each
// box's corners are rotated and the axis-aligned box around them taken, then clipped.
LabelledImage rotate_about_center(const LabelledImage& image, double degrees);
// Zoom about the image centre by `factor` (same size: < 1 pads grey, > 1 cuts the border).
LabelledImage scale_about_center(const LabelledImage& image, double factor);
// Cuts `roi` out (clipped to the image) and resizes it back to the input size; boxes less than
// half inside are dropped, the others clipped.
LabelledImage crop_and_resize(const LabelledImage& image, const cv::Rect& roi);
// 2x2 mosaic of four images, each scaled to half of `size` (order: top-left, top-right,
// bottom-left, bottom-right).
LabelledImage mosaic(const std::vector<LabelledImage>& four, cv::Size size);

// Photometric changes (boxes unchanged).
cv::Mat adjust_brightness(const cv::Mat& bgr, double factor);  // 0.7..1.3 in the paper
// hue_shift in degrees (OpenCV stores hue in 2-degree units), saturation/value as factors.
cv::Mat shift_hsv(const cv::Mat& bgr, double hue_shift_deg, double saturation_factor,
                  double value_factor);
cv::Mat add_gaussian_noise(const cv::Mat& bgr, double sigma, uint64_t seed);

// Probability of each augmentation for one training image, and its ranges (the paper's).
struct YoloAugmentOptions {
  double mosaic_probability = 0.25;
  double rotate_probability = 0.5;  // by one of +-15, +-30, +-45 degrees
  double flip_probability = 0.5;
  double scale_probability = 0.5;  // 0.5..1.5
  double min_scale = 0.5, max_scale = 1.5;
  double crop_probability = 0.3;  // a random crop keeping 70 % of the area
  double crop_area = 0.7;
  double hsv_probability = 0.5;         // H +-10 degrees, S and V +-30 %
  double brightness_probability = 0.5;  // +-30 %
  double noise_probability = 0.3;       // sigma 5..25
  double min_noise_sigma = 5, max_noise_sigma = 25;
};

// Geometric then photometric augmentations of one image (mosaic is applied by
// yolo_dataset_image, which has to render four scenes for it).
LabelledImage augment(const LabelledImage& image, const YoloAugmentOptions& options,
                      std::mt19937_64& rng);

enum class DatasetSplit { kTrain, kVal, kTest };
const char* split_name(DatasetSplit split);                      // "train", "val", "test"
std::optional<DatasetSplit> parse_split(std::string_view name);  // the inverse of split_name
// The paper's 80/10/10 split, deterministic by index: in each run of ten consecutive indices,
// eight are train, the ninth val, the tenth test.
DatasetSplit split_for_index(int index);

struct YoloDatasetOptions {
  int width = 640, height = 480;
  uint64_t seed = 1;
  int supersample = 1;            // renderer anti-aliasing (1 is plenty for detector training)
  bool augment_val_test = false;  // val/test images are clean renders unless set
  SceneKind kind = SceneKind::kDefault;  // wide: the conditions of wide_scene.h
  YoloAugmentOptions augment;
};

// Image `index` of the dataset: scenes seeded from options.seed and index, augmented (train
// split, or all splits with augment_val_test) with an RNG seeded the same way. Deterministic.
LabelledImage yolo_dataset_image(const YoloDatasetOptions& options, int index);

// "class cx cy w h" per box, normalised to 0..1 by the image size, one line each.
std::string yolo_label_text(const LabelledImage& image);
// Ultralytics data.yaml for a dataset rooted at `root`.
std::string yolo_data_yaml(const std::string& root);

}  // namespace camruler::synth
