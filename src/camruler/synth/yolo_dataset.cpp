#include "camruler/synth/yolo_dataset.h"

#include "camruler/core/enum_names.h"

#include "camruler/synth/scene.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace camruler::synth {
namespace {

const cv::Scalar kBorder(114, 114, 114);  // Ultralytics' letterbox grey

cv::Rect2d image_rect(const cv::Mat& m) {
  return {0, 0, double(m.cols), double(m.rows)};
}

// Applies a 2x3 affine map, given in pixel-index coordinates (pixel i's centre at i, as
// warpAffine uses), to the image (same size) and to each box's corners. Boxes are continuous
// (pixel i spans i..i+1), so their map is the image's conjugated by the half-pixel shift.
LabelledImage warp(const LabelledImage& image, const cv::Matx23d& m_index) {
  LabelledImage out;
  cv::warpAffine(image.bgr, out.bgr, cv::Mat(m_index), image.bgr.size(), cv::INTER_LINEAR,
                 cv::BORDER_CONSTANT, kBorder);
  cv::Matx23d m = m_index;
  m(0, 2) += 0.5 * (1 - m(0, 0) - m(0, 1));
  m(1, 2) += 0.5 * (1 - m(1, 0) - m(1, 1));
  std::vector<LabelledBox> moved;
  for (const auto& b : image.boxes) {
    const auto& r = b.box_in_image;
    const std::array<cv::Vec3d, 4> corners{cv::Vec3d(r.x, r.y, 1), cv::Vec3d(r.x + r.width, r.y, 1),
                                           cv::Vec3d(r.x + r.width, r.y + r.height, 1),
                                           cv::Vec3d(r.x, r.y + r.height, 1)};
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& c : corners) {
      const cv::Vec2d p = m * c;
      x0 = std::min(x0, p[0]), y0 = std::min(y0, p[1]);
      x1 = std::max(x1, p[0]), y1 = std::max(y1, p[1]);
    }
    moved.push_back({b.class_id, cv::Rect2d(x0, y0, x1 - x0, y1 - y0)});
  }
  out.boxes = clip_boxes(moved, image_rect(out.bgr));
  return out;
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
bool chance(std::mt19937_64& rng, double p) {
  return uniform(rng, 0, 1) < p;
}

uint64_t mix(uint64_t seed, uint64_t index) {
  // splitmix64 step: neighbouring indices get unrelated streams.
  uint64_t z = seed * 0x9E3779B97F4A7C15ull + index + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

LabelledImage render_labelled(const YoloDatasetOptions& options, uint64_t scene_seed) {
  RandomSceneOptions scene_options;
  scene_options.width = options.width;
  scene_options.height = options.height;
  SceneSpec spec = scene_of_kind(options.kind, scene_options, scene_seed);
  spec.supersample = options.supersample;
  spec.jpeg_quality = 0;  // written once, by the caller
  return labelled_from_scene(render_scene(spec));
}

}  // namespace

std::vector<LabelledBox> clip_boxes(const std::vector<LabelledBox>& boxes,
                                    const cv::Rect2d& bounds) {
  std::vector<LabelledBox> out;
  for (const auto& b : boxes) {
    const double area = b.box_in_image.area();
    const cv::Rect2d inside = b.box_in_image & bounds;
    if (area <= 0 || inside.area() < 0.5 * area) continue;
    out.push_back({b.class_id, inside});
  }
  return out;
}

LabelledImage labelled_from_scene(const RenderedScene& scene) {
  LabelledImage out;
  out.bgr = scene.bgr.clone();
  std::vector<LabelledBox> boxes;
  for (const auto& corners : scene.truth.sheet_corners_in_image) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& c : corners) {
      x0 = std::min(x0, c.x), y0 = std::min(y0, c.y);
      x1 = std::max(x1, c.x), y1 = std::max(y1, c.y);
    }
    boxes.push_back({kYoloClassSheet, cv::Rect2d(x0, y0, x1 - x0, y1 - y0)});
  }
  for (const auto& o : scene.truth.objects) boxes.push_back({kYoloClassObject, o.bbox_in_image});
  out.boxes = clip_boxes(boxes, image_rect(out.bgr));
  return out;
}

LabelledImage flip_horizontal(const LabelledImage& image) {
  LabelledImage out;
  cv::flip(image.bgr, out.bgr, 1);
  for (const auto& b : image.boxes) {
    const auto& r = b.box_in_image;
    out.boxes.push_back(
        {b.class_id, cv::Rect2d(image.bgr.cols - r.x - r.width, r.y, r.width, r.height)});
  }
  return out;
}

LabelledImage rotate_about_center(const LabelledImage& image, double degrees) {
  const cv::Point2f center(float(image.bgr.cols - 1) / 2.f, float(image.bgr.rows - 1) / 2.f);
  const cv::Mat m = cv::getRotationMatrix2D(center, degrees, 1.0);
  return warp(image, cv::Matx23d(m));
}

LabelledImage scale_about_center(const LabelledImage& image, double factor) {
  const double cx = (image.bgr.cols - 1) / 2.0, cy = (image.bgr.rows - 1) / 2.0;  // index frame
  return warp(image, cv::Matx23d(factor, 0, (1 - factor) * cx, 0, factor, (1 - factor) * cy));
}

LabelledImage crop_and_resize(const LabelledImage& image, const cv::Rect& roi) {
  const cv::Rect r = roi & cv::Rect(0, 0, image.bgr.cols, image.bgr.rows);
  LabelledImage out;
  if (r.empty()) return out;
  cv::resize(image.bgr(r), out.bgr, image.bgr.size(), 0, 0, cv::INTER_LINEAR);
  const double sx = double(image.bgr.cols) / r.width, sy = double(image.bgr.rows) / r.height;
  for (const auto& b : clip_boxes(image.boxes, cv::Rect2d(r))) {
    const auto& q = b.box_in_image;
    out.boxes.push_back(
        {b.class_id, cv::Rect2d((q.x - r.x) * sx, (q.y - r.y) * sy, q.width * sx, q.height * sy)});
  }
  return out;
}

LabelledImage mosaic(const std::vector<LabelledImage>& four, cv::Size size) {
  LabelledImage out;
  out.bgr = cv::Mat(size, CV_8UC3, kBorder);
  const int hw = size.width / 2, hh = size.height / 2;
  for (size_t k = 0; k < four.size() && k < 4; ++k) {
    const auto& in = four[k];
    if (in.bgr.empty()) continue;
    const int ox = int(k % 2) * hw, oy = int(k / 2) * hh;
    cv::Mat tile;
    cv::resize(in.bgr, tile, cv::Size(hw, hh), 0, 0, cv::INTER_AREA);
    tile.copyTo(out.bgr(cv::Rect(ox, oy, hw, hh)));
    const double sx = double(hw) / in.bgr.cols, sy = double(hh) / in.bgr.rows;
    for (const auto& b : in.boxes) {
      const auto& q = b.box_in_image;
      out.boxes.push_back(
          {b.class_id, cv::Rect2d(ox + q.x * sx, oy + q.y * sy, q.width * sx, q.height * sy)});
    }
  }
  return out;
}

cv::Mat adjust_brightness(const cv::Mat& bgr, double factor) {
  cv::Mat out;
  bgr.convertTo(out, -1, factor, 0);
  return out;
}

cv::Mat shift_hsv(const cv::Mat& bgr, double hue_shift_deg, double saturation_factor,
                  double value_factor) {
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  const int dh = int(std::lround(hue_shift_deg / 2));
  for (int y = 0; y < hsv.rows; ++y) {
    auto* p = hsv.ptr<cv::Vec3b>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      p[x][0] = uint8_t(((p[x][0] + dh) % 180 + 180) % 180);
      p[x][1] = cv::saturate_cast<uint8_t>(p[x][1] * saturation_factor);
      p[x][2] = cv::saturate_cast<uint8_t>(p[x][2] * value_factor);
    }
  }
  cv::Mat out;
  cv::cvtColor(hsv, out, cv::COLOR_HSV2BGR);
  return out;
}

cv::Mat add_gaussian_noise(const cv::Mat& bgr, double sigma, uint64_t seed) {
  cv::Mat noise(bgr.size(), CV_32FC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
  cv::Mat f;
  bgr.convertTo(f, CV_32FC3);
  f += noise;
  cv::Mat out;
  f.convertTo(out, CV_8UC3);
  return out;
}

LabelledImage augment(const LabelledImage& image, const YoloAugmentOptions& o,
                      std::mt19937_64& rng) {
  LabelledImage out = image;
  if (chance(rng, o.rotate_probability)) {
    static constexpr double kAngles[] = {-45, -30, -15, 15, 30, 45};
    out = rotate_about_center(out, kAngles[std::uniform_int_distribution<int>(0, 5)(rng)]);
  }
  if (chance(rng, o.flip_probability)) out = flip_horizontal(out);
  if (chance(rng, o.scale_probability))
    out = scale_about_center(out, uniform(rng, o.min_scale, o.max_scale));
  if (chance(rng, o.crop_probability)) {
    const double k = std::sqrt(o.crop_area);
    const int w = std::max(1, int(std::lround(out.bgr.cols * k)));
    const int h = std::max(1, int(std::lround(out.bgr.rows * k)));
    const int x = std::uniform_int_distribution<int>(0, out.bgr.cols - w)(rng);
    const int y = std::uniform_int_distribution<int>(0, out.bgr.rows - h)(rng);
    out = crop_and_resize(out, cv::Rect(x, y, w, h));
  }
  if (chance(rng, o.hsv_probability))
    out.bgr =
        shift_hsv(out.bgr, uniform(rng, -10, 10), uniform(rng, 0.7, 1.3), uniform(rng, 0.7, 1.3));
  if (chance(rng, o.brightness_probability))
    out.bgr = adjust_brightness(out.bgr, uniform(rng, 0.7, 1.3));
  if (chance(rng, o.noise_probability))
    out.bgr =
        add_gaussian_noise(out.bgr, uniform(rng, o.min_noise_sigma, o.max_noise_sigma), rng());
  return out;
}

const char* split_name(DatasetSplit split) {
  switch (split) {
    case DatasetSplit::kTrain:
      return "train";
    case DatasetSplit::kVal:
      return "val";
    case DatasetSplit::kTest:
      return "test";
  }
  return "train";
}

std::optional<DatasetSplit> parse_split(std::string_view name) {
  constexpr DatasetSplit kAll[] = {DatasetSplit::kTrain, DatasetSplit::kVal, DatasetSplit::kTest};
  return parse_by_name(name, kAll, split_name);
}

DatasetSplit split_for_index(int index) {
  const int k = ((index % 10) + 10) % 10;
  return k < 8 ? DatasetSplit::kTrain : k == 8 ? DatasetSplit::kVal : DatasetSplit::kTest;
}

LabelledImage yolo_dataset_image(const YoloDatasetOptions& options, int index) {
  std::mt19937_64 rng(mix(options.seed, uint64_t(index)));
  const uint64_t scene_seed = mix(options.seed + 1, uint64_t(index));
  const bool augmenting =
      options.augment_val_test || split_for_index(index) == DatasetSplit::kTrain;
  if (!augmenting) return render_labelled(options, scene_seed);
  LabelledImage base;
  if (chance(rng, options.augment.mosaic_probability)) {
    std::vector<LabelledImage> four;
    for (uint64_t k = 0; k < 4; ++k) four.push_back(render_labelled(options, scene_seed + k));
    base = mosaic(four, cv::Size(options.width, options.height));
  } else {
    base = render_labelled(options, scene_seed);
  }
  return augment(base, options.augment, rng);
}

std::string yolo_label_text(const LabelledImage& image) {
  std::string text;
  const double w = image.bgr.cols, h = image.bgr.rows;
  for (const auto& b : image.boxes) {
    const auto& r = b.box_in_image;
    auto unit = [](double v) { return std::clamp(v, 0.0, 1.0); };
    char line[128];
    std::snprintf(line, sizeof line, "%d %.6f %.6f %.6f %.6f\n", b.class_id,
                  unit((r.x + r.width / 2) / w), unit((r.y + r.height / 2) / h), unit(r.width / w),
                  unit(r.height / h));
    text += line;
  }
  return text;
}

std::string yolo_data_yaml(const std::string& root) {
  return "# camruler dataset synth: two-class YOLO dataset (see docs/DATASET.md)\n"
         "path: " +
         root +
         "\n"
         "train: images/train\n"
         "val: images/val\n"
         "test: images/test\n"
         "nc: 2\n"
         "names: [A4_Sheet, Object]\n";
}

}  // namespace camruler::synth
