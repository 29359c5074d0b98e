#include "camruler/detect/yolo_detector.h"

#include "camruler/detect/letterbox.h"
#include "camruler/detect/nms.h"
#include "camruler/detect/yolo_graph.h"
#include "camruler/detect/yolo_head.h"
#include "camruler/detect/yolo_options_check.h"

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <iterator>

namespace camruler::detect {

std::string to_string(YoloRoute route) {
  switch (route) {
    case YoloRoute::kHeadCut:
      return "head-cut (graph cut at the per-scale head outputs, decode in C++, any input size)";
    case YoloRoute::kWholeGraph:
      return "whole-graph (decoded output run as exported, fixed input size)";
  }
  return "unknown";
}

struct YoloDetector::Impl {
  YoloOptions options;
  YoloModelInfo info;
  cv::Size input;
  int num_classes = 0;
  std::vector<float> class_thresholds;
  cv::dnn::Net net;
  std::vector<std::string> output_names;
  YoloTimings timings;

  std::vector<std::vector<Detection>> run(const std::vector<cv::Mat>& images);
};

namespace {

bool fail(std::string* error, const std::string& why) {
  if (error) *error = why;
  return false;
}

std::optional<PreparedYoloGraph> prepare(const YoloOptions& options, std::string* error) {
  if (const std::string problem = yolo_options_problem(options); !problem.empty()) {
    fail(error, problem);
    return std::nullopt;
  }
  const auto bytes = read_yolo_model(options, error);
  if (!bytes) return std::nullopt;
  std::string why;
  auto prepared = prepare_yolo_graph(*bytes, options.input_size, options.input_height, &why);
  if (!prepared && error) {
    *error = options.model_bytes.empty() ? "'" + options.model_path + "': " + why : why;
  }
  return prepared;
}

std::string first_line(const std::string& s) {
  std::string line = s.substr(0, s.find('\n'));
  return line.size() > 300 ? line.substr(0, 300) + "..." : line;
}

cv::Mat as_bgr(const cv::Mat& image) {
  if (image.type() == CV_8UC3) return image;
  cv::Mat bgr;
  if (image.type() == CV_8UC1) {
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  } else if (image.type() == CV_8UC4) {
    cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  } else {
    cv::Mat eight;
    image.convertTo(eight, CV_8U);
    return as_bgr(eight);
  }
  return bgr;
}

}  // namespace

std::optional<YoloModelInfo> YoloDetector::inspect(const YoloOptions& options, std::string* error) {
  auto prepared = prepare(options, error);
  if (!prepared) return std::nullopt;
  return prepared->info;
}

std::optional<std::vector<uint8_t>> YoloDetector::rewritten_model(const YoloOptions& options,
                                                                  std::string* error) {
  auto prepared = prepare(options, error);
  if (!prepared) return std::nullopt;
  return std::move(prepared->onnx);
}

std::unique_ptr<YoloDetector> YoloDetector::create(const YoloOptions& options, std::string* error) {
  auto prepared = prepare(options, error);
  if (!prepared) return nullptr;
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->options.model_bytes.clear();
  impl->info = prepared->info;
  impl->input = {prepared->input_width, prepared->input_height};
  impl->num_classes = prepared->num_classes;
  impl->class_thresholds = class_thresholds_for(options, impl->info.names, impl->num_classes);
  if (options.threads > 0) cv::setNumThreads(options.threads);
  const std::string where = options.model_bytes.empty() ? "'" + options.model_path + "': " : "";
  try {
    impl->net = cv::dnn::readNetFromONNX(prepared->onnx);
    if (impl->net.empty()) {
      fail(error, where + "OpenCV could not import the rewritten model");
      return nullptr;
    }
    impl->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    impl->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    impl->output_names = impl->net.getUnconnectedOutLayersNames();
    // One forward pass now, so that a model OpenCV cannot run fails here, not on the first image.
    const int sizes[] = {1, 3, impl->input.height, impl->input.width};
    impl->net.setInput(cv::Mat(4, sizes, CV_32F, cv::Scalar(114.0 / 255)));
    std::vector<cv::Mat> outs;
    impl->net.forward(outs, impl->output_names);
    const std::size_t expected =
        impl->info.route == YoloRoute::kHeadCut ? impl->info.head_outputs.size() : std::size_t(1);
    if (outs.size() != expected) {
      fail(error, where + "OpenCV produced " + std::to_string(outs.size()) +
                      " outputs instead of " + std::to_string(expected));
      return nullptr;
    }
    for (const cv::Mat& o : outs) {
      const bool ok = impl->info.route == YoloRoute::kHeadCut
                          ? (o.dims == 4 && o.size[1] == 4 * impl->info.reg_max + impl->num_classes)
                          : (o.dims == 3 && o.size[1] == 4 + impl->num_classes);
      if (!ok) {
        fail(error, where + "OpenCV's output of the model has an unexpected shape");
        return nullptr;
      }
    }
  } catch (const cv::Exception& e) {
    fail(error, where + "OpenCV cannot run this model: " + first_line(e.what()));
    return nullptr;
  }
  return std::unique_ptr<YoloDetector>(new YoloDetector(std::move(impl)));
}

YoloDetector::YoloDetector(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
YoloDetector::~YoloDetector() = default;

const std::vector<std::string>& YoloDetector::class_names() const {
  return impl_->info.names;
}
const YoloModelInfo& YoloDetector::info() const {
  return impl_->info;
}
const YoloOptions& YoloDetector::options() const {
  return impl_->options;
}
int YoloDetector::input_size() const {
  return impl_->input.width;
}
int YoloDetector::input_height() const {
  return impl_->input.height;
}
const YoloTimings& YoloDetector::last_timings() const {
  return impl_->timings;
}

std::vector<Detection> YoloDetector::detect(const cv::Mat& bgr) {
  impl_->timings = {};
  return impl_->run({bgr}).front();
}

std::vector<std::vector<Detection>> YoloDetector::detect_batch(const std::vector<cv::Mat>& images) {
  std::vector<std::vector<Detection>> out;
  out.reserve(images.size());
  impl_->timings = {};
  const std::size_t step = std::size_t(impl_->options.max_batch);
  for (std::size_t i = 0; i < images.size(); i += step) {
    const std::size_t end = std::min(images.size(), i + step);
    auto part = impl_->run(std::vector<cv::Mat>(images.begin() + i, images.begin() + end));
    std::move(part.begin(), part.end(), std::back_inserter(out));
  }
  return out;
}

std::vector<std::vector<Detection>> YoloDetector::Impl::run(const std::vector<cv::Mat>& images) {
  using Clock = std::chrono::steady_clock;
  auto ms_since = [](Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  };
  const auto t0 = Clock::now();
  std::vector<std::vector<Detection>> results(images.size());
  std::vector<Letterbox> boxes;
  std::vector<cv::Mat> inputs;
  std::vector<std::size_t> which;  // index into images of each network input
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (images[i].empty()) continue;
    boxes.push_back(letterbox_for(images[i].size(), input));
    inputs.push_back(letterbox_image(as_bgr(images[i]), boxes.back()));
    which.push_back(i);
  }
  if (inputs.empty()) return results;
  // RGB, 1/255, NCHW float: Ultralytics' preprocess.
  net.setInput(cv::dnn::blobFromImages(inputs, 1.0 / 255, cv::Size(), cv::Scalar(), true, false));
  timings.preprocess_ms += ms_since(t0);
  const auto t1 = Clock::now();
  std::vector<cv::Mat> outs;
  net.forward(outs, output_names);
  timings.forward_ms += ms_since(t1);
  const auto t2 = Clock::now();
  if (info.route == YoloRoute::kHeadCut) {
    std::sort(outs.begin(), outs.end(),
              [](const cv::Mat& a, const cv::Mat& b) { return a.size[2] > b.size[2]; });
  }
  NmsOptions nms_options;
  nms_options.iou_threshold = options.iou_threshold;
  nms_options.agnostic = options.agnostic_nms;
  nms_options.max_keep = options.max_detections;
  for (std::size_t b = 0; b < inputs.size(); ++b) {
    std::vector<Candidate> candidates;
    if (info.route == YoloRoute::kHeadCut) {
      std::vector<HeadLevel> levels;
      for (const cv::Mat& o : outs) {
        levels.push_back({o.ptr<float>(int(b)), o.size[2], o.size[3], input.height / o.size[2]});
      }
      candidates = decode_head(levels, num_classes, info.reg_max, class_thresholds);
    } else {
      candidates =
          decode_output(outs[0].ptr<float>(int(b)), outs[0].size[2], num_classes, class_thresholds);
    }
    std::vector<Detection>& found = results[which[b]];
    for (int k : nms(candidates, nms_options)) {
      const Candidate& c = candidates[std::size_t(k)];
      found.push_back({image_from_input(c.box, boxes[b]), c.class_id,
                       info.names[std::size_t(c.class_id)], c.score});
    }
  }
  timings.postprocess_ms += ms_since(t2);
  timings.images += int(inputs.size());
  return results;
}

}  // namespace camruler::detect
