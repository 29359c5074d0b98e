#include "camruler/detect/yolo_segmenter.h"

#include "camruler/detect/letterbox.h"
#include "camruler/detect/nms.h"
#include "camruler/detect/yolo_graph.h"
#include "camruler/detect/yolo_head.h"
#include "camruler/detect/yolo_options_check.h"

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

namespace camruler::detect {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// The cut graph's outputs told apart by shape: the detect levels have 4 * reg_max + nc
// channels, the others nm; of those the largest is the prototypes (stride 4), the rest are the
// coefficient levels (strides 8, 16, 32). Levels finest first.
struct SegmentOutputs {
  std::vector<cv::Mat> levels, coeffs;
  cv::Mat protos;
};
std::optional<SegmentOutputs> sort_outputs(std::vector<cv::Mat> outs, int head_channels, int nm,
                                           std::size_t num_levels) {
  std::sort(outs.begin(), outs.end(),
            [](const cv::Mat& a, const cv::Mat& b) { return a.size[2] > b.size[2]; });
  SegmentOutputs s;
  for (const cv::Mat& o : outs) {
    if (o.dims != 4) return std::nullopt;
    if (o.size[1] == head_channels) {
      s.levels.push_back(o);
    } else if (o.size[1] == nm && s.protos.empty()) {
      s.protos = o;
    } else if (o.size[1] == nm) {
      s.coeffs.push_back(o);
    }
  }
  if (s.levels.size() != num_levels || s.coeffs.size() != num_levels || s.protos.empty())
    return std::nullopt;
  for (std::size_t l = 0; l < num_levels; ++l) {
    if (s.levels[l].size[2] != s.coeffs[l].size[2] || s.levels[l].size[3] != s.coeffs[l].size[3])
      return std::nullopt;
  }
  return s;
}

float sigmoid(float x) {
  return 1.0f / (1.0f + std::exp(-x));
}

// A candidate and the anchor it comes from (level, cell), whose coefficients give its mask.
struct Anchored {
  std::size_t level = 0, cell = 0;
};

// Candidates of one level. Each cell that can pass the gate is decoded by decode_head as a 1 x 1
// level of its own and moved back to its cell, so that boxes and scores are the detector's
// (within float rounding) while the anchor of every candidate stays known.
void level_candidates(const HeadLevel& level, std::size_t level_index, int nc, int reg_max,
                      const std::vector<float>& thresholds, std::vector<Candidate>* candidates,
                      std::vector<Anchored>* anchors) {
  const std::size_t plane = std::size_t(level.height) * level.width;
  const int channels = 4 * reg_max + nc;
  const float lowest = *std::min_element(thresholds.begin(), thresholds.end());
  std::vector<float> cell(std::size_t(channels), 0.0f);
  for (std::size_t a = 0; a < plane; ++a) {
    float best = level.data[std::size_t(4 * reg_max) * plane + a];
    for (int c = 1; c < nc; ++c) best = std::max(best, level.data[(4 * reg_max + c) * plane + a]);
    if (!(sigmoid(best) > lowest)) continue;  // cannot pass any class's gate
    for (int k = 0; k < channels; ++k) cell[std::size_t(k)] = level.data[k * plane + a];
    const auto one = decode_head({{cell.data(), 1, 1, level.stride}}, nc, reg_max, thresholds);
    if (one.empty()) continue;
    Candidate c = one.front();
    c.box.x += double(a % level.width) * level.stride;
    c.box.y += double(a / level.width) * level.stride;
    candidates->push_back(c);
    anchors->push_back({level_index, a});
  }
}

// The nm mask coefficients of one anchor (its level's coefficient tensor at its cell).
std::vector<float> coefficients_of(const SegmentOutputs& outs, const Anchored& a, int nm) {
  const cv::Mat& m = outs.coeffs[a.level];
  const std::size_t plane = std::size_t(m.size[2]) * m.size[3];
  std::vector<float> c(static_cast<std::size_t>(nm), 0.0f);
  for (int j = 0; j < nm; ++j) c[std::size_t(j)] = m.ptr<float>(0)[j * plane + a.cell];
  return c;
}

// 8-bit gray and BGRA as BGR; empty for anything else.
cv::Mat as_bgr(const cv::Mat& image) {
  cv::Mat bgr = image;
  if (image.type() == CV_8UC1) cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  if (image.type() == CV_8UC4) cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  return bgr.type() == CV_8UC3 ? bgr : cv::Mat();
}

}  // namespace

struct YoloSegmenter::Impl {
  YoloOptions options;
  YoloModelInfo info;
  cv::Size input;
  int num_classes = 0;
  int num_masks = 0;
  std::vector<float> class_thresholds;
  cv::dnn::Net net;
  std::vector<std::string> output_names;
  YoloTimings timings;

  std::optional<SegmentOutputs> forward(const cv::Mat& blob);
  std::vector<SegmentedDetection> run(const cv::Mat& bgr, bool with_masks);
};

std::optional<SegmentOutputs> YoloSegmenter::Impl::forward(const cv::Mat& blob) {
  net.setInput(blob);
  std::vector<cv::Mat> outs;
  net.forward(outs, output_names);
  return sort_outputs(std::move(outs), 4 * info.reg_max + num_classes, num_masks,
                      info.head_outputs.size());
}

std::unique_ptr<YoloSegmenter> YoloSegmenter::create(const YoloOptions& options,
                                                     std::string* error) {
  std::string why = yolo_options_problem(options);
  const std::string where = options.model_bytes.empty() ? "'" + options.model_path + "': " : "";
  auto failed = [&](const std::string& text) -> std::unique_ptr<YoloSegmenter> {
    if (error) *error = text;
    return nullptr;
  };
  if (!why.empty()) return failed(why);
  const auto bytes = read_yolo_model(options, &why);
  if (!bytes) return failed(why);
  auto prepared =
      prepare_yolo_segment_graph(*bytes, options.input_size, options.input_height, &why);
  if (!prepared) return failed(where + why);
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->options.model_bytes.clear();
  impl->info = prepared->info;
  impl->input = {prepared->input_width, prepared->input_height};
  impl->num_classes = prepared->num_classes;
  impl->num_masks = prepared->num_masks;
  impl->class_thresholds = class_thresholds_for(options, impl->info.names, impl->num_classes);
  if (options.threads > 0) cv::setNumThreads(options.threads);
  try {
    impl->net = cv::dnn::readNetFromONNX(prepared->onnx);
    if (impl->net.empty()) return failed(where + "OpenCV could not import the rewritten model");
    impl->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    impl->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    impl->output_names = impl->net.getUnconnectedOutLayersNames();
    // One forward pass now, so that a model OpenCV cannot run fails here, not on the first image.
    const int sizes[] = {1, 3, impl->input.height, impl->input.width};
    if (!impl->forward(cv::Mat(4, sizes, CV_32F, cv::Scalar(114.0 / 255))))
      return failed(where + "OpenCV's outputs of the model have unexpected shapes");
  } catch (const cv::Exception& e) {
    const std::string what = e.what();
    return failed(where + "OpenCV cannot run this model: " + what.substr(0, what.find('\n')));
  }
  return std::unique_ptr<YoloSegmenter>(new YoloSegmenter(std::move(impl)));
}

YoloSegmenter::YoloSegmenter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
YoloSegmenter::~YoloSegmenter() = default;

const std::vector<std::string>& YoloSegmenter::class_names() const {
  return impl_->info.names;
}
const YoloModelInfo& YoloSegmenter::info() const {
  return impl_->info;
}
int YoloSegmenter::num_masks() const {
  return impl_->num_masks;
}
int YoloSegmenter::input_size() const {
  return impl_->input.width;
}
int YoloSegmenter::input_height() const {
  return impl_->input.height;
}
const YoloTimings& YoloSegmenter::last_timings() const {
  return impl_->timings;
}

std::vector<SegmentedDetection> YoloSegmenter::segment(const cv::Mat& bgr) {
  return impl_->run(bgr, true);
}

std::vector<Detection> YoloSegmenter::detect(const cv::Mat& bgr) {
  std::vector<Detection> out;
  for (SegmentedDetection& s : impl_->run(bgr, false)) out.push_back(std::move(s.detection));
  return out;
}

std::vector<SegmentedDetection> YoloSegmenter::Impl::run(const cv::Mat& image, bool with_masks) {
  timings = {};
  if (image.empty()) return {};
  const auto t0 = Clock::now();
  const cv::Mat bgr = as_bgr(image);
  if (bgr.empty()) return {};
  const Letterbox lb = letterbox_for(bgr.size(), input);
  // RGB, 1/255, NCHW float: Ultralytics' preprocess.
  const cv::Mat blob = cv::dnn::blobFromImage(letterbox_image(bgr, lb), 1.0 / 255, cv::Size(),
                                              cv::Scalar(), true, false);
  timings.preprocess_ms = ms_since(t0);
  const auto t1 = Clock::now();
  const auto outs = forward(blob);
  timings.forward_ms = ms_since(t1);
  if (!outs) return {};
  const auto t2 = Clock::now();
  std::vector<Candidate> candidates;
  std::vector<Anchored> anchors;
  for (std::size_t l = 0; l < outs->levels.size(); ++l) {
    const cv::Mat& o = outs->levels[l];
    level_candidates({o.ptr<float>(0), o.size[2], o.size[3], input.height / o.size[2]}, l,
                     num_classes, info.reg_max, class_thresholds, &candidates, &anchors);
  }
  NmsOptions nms_options;
  nms_options.iou_threshold = options.iou_threshold;
  nms_options.agnostic = options.agnostic_nms;
  nms_options.max_keep = options.max_detections;
  const cv::Mat& p = outs->protos;
  const PrototypeTensor protos{p.ptr<float>(0), p.size[1], p.size[2], p.size[3]};
  std::vector<SegmentedDetection> found;
  for (int k : nms(candidates, nms_options)) {
    const Candidate& c = candidates[std::size_t(k)];
    SegmentedDetection s;
    s.detection = {image_from_input(c.box, lb), c.class_id, info.names[std::size_t(c.class_id)],
                   c.score};
    if (with_masks) {
      const auto coeffs = coefficients_of(*outs, anchors[std::size_t(k)], num_masks);
      s.mask = instance_mask_in_image(protos, coeffs.data(), c.box, lb);
    }
    found.push_back(std::move(s));
  }
  timings.postprocess_ms = ms_since(t2);
  timings.images = 1;
  return found;
}

}  // namespace camruler::detect
