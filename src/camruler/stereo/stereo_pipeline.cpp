#include "camruler/stereo/stereo_pipeline.h"

#include "camruler/detect/frame_parallel_detector.h"
#include "camruler/detect/letterbox.h"
#include "camruler/detect/yolo_detector.h"
#include "camruler/stereo/board_calibration.h"
#include "camruler/stereo/box_occlusion.h"
#include "camruler/stereo/object_extent.h"
#include "camruler/stereo/rectifier.h"
#include "camruler/track/track_smoother.h"
#include "camruler/track/tracker.h"

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <deque>
#include <future>

namespace camruler::stereo {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// A tracked object with the detection it matched in this frame, or its own box when it was
// carried without one.
LeftObject object_of_track(const track::TrackedObject& track,
                           const std::vector<detect::Detection>& detections) {
  if (track.detection_index >= 0)
    return {track.track_id, detections[size_t(track.detection_index)]};
  return {track.track_id,
          detect::Detection{track.box_in_image, track.class_id, track.class_name, track.score}};
}

}  // namespace

struct StereoPipeline::Impl {
  // A frame read, rectified and (with several detectors) handed to one, waiting its turn.
  struct Ahead {
    cv::Mat left, right;
    std::optional<std::future<std::vector<detect::Detection>>> detections;
  };

  StereoPipelineOptions options;
  const SuppliedObjects* supplied = nullptr;  // into options.objects
  DistanceModel model;
  MatchOptions match;
  bool rectify = false;
  std::optional<Rectifier> rectifier;
  std::unique_ptr<detect::YoloDetector> detector;       // detect_workers 1
  std::unique_ptr<detect::FrameParallelDetector> pool;  // more
  std::unique_ptr<track::MultiObjectTracker> tracker;
  std::optional<track::TrackValueSmoother> smooth_distance, smooth_width, smooth_height;
  std::vector<track::TrackedObject> carried;  // tracks of the last detection frame
  std::deque<Ahead> ahead;
  std::size_t lookahead = 1;
  long pushed = 0, measured = 0;
  bool finishing = false;
  StereoStageTimes total;

  std::optional<PipelineError> set_up_first_frame(cv::Size size);
  cv::Point2d principal_point(cv::Size size) const;
  std::optional<PipelineError> make_detector(cv::Size frame_size);
  std::vector<LeftObject> objects_of_frame(Ahead& current);
  void smooth(std::vector<StereoObject>& objects);
  StereoFrame measure(Ahead current);
};

std::optional<PipelineError> StereoPipeline::Impl::make_detector(cv::Size frame_size) {
  const auto& source = std::get<DetectorObjects>(options.objects);
  detect::YoloOptions yo;
  yo.model_path = source.model_path;
  yo.input_size = source.input_size;
  if (!source.square) {
    const cv::Size input = detect::rect_input_size(frame_size, source.input_size);
    yo.input_size = input.width;
    yo.input_height = input.height;
  }
  yo.conf_threshold = source.conf_threshold;
  std::string why;
  if (options.detect_workers == 1)
    detector = detect::YoloDetector::create(yo, &why);
  else
    pool = detect::FrameParallelDetector::create(yo, options.detect_workers, &why);
  if (detector || pool) return std::nullopt;
  return PipelineError{PipelineStatus::kModelUnavailable, why};
}

// The measured (rectified) left camera's principal point; the image centre without a calibration.
cv::Point2d StereoPipeline::Impl::principal_point(cv::Size size) const {
  if (const auto& calib = options.calibration) {
    const cv::Mat& k = rectify && !calib->left_projection.empty() ? calib->left_projection
                                                                  : calib->left_camera_matrix;
    if (!k.empty()) return {k.at<double>(0, 2), k.at<double>(1, 2)};
  }
  return {0.5 * (size.width - 1), 0.5 * (size.height - 1)};
}

// What the first frame's size decides: the calibration check, rectification, the detector.
std::optional<PipelineError> StereoPipeline::Impl::set_up_first_frame(cv::Size size) {
  if (auto& calib = options.calibration) {
    if (calib->image_size.area() > 0 && calib->image_size != size) {
      return PipelineError{
          PipelineStatus::kBadInput,
          cv::format("the calibration is for %dx%d images but the frames are %dx%d; calibrate "
                     "at this size",
                     calib->image_size.width, calib->image_size.height, size.width, size.height)};
    }
    calib->image_size = size;
    if (rectify) {
      if (!calib->has_rectification()) compute_rectification(*calib);
      rectifier.emplace(*calib);
      if (!options.model) model.focal_px = calib->focal_px();
    }
  }
  if (!supplied) {
    if (auto error = make_detector(size)) return error;
  }
  match.band_px = options.band_px >= 0              ? options.band_px
                  : rectify || !options.calibration ? 3
                                                    : std::max(3, size.height / 20);
  return std::nullopt;
}

// The frame's left objects with their ids: detected (or waited for), supplied, or carried on by
// the tracks' velocity between detection frames.
std::vector<LeftObject> StereoPipeline::Impl::objects_of_frame(Ahead& current) {
  auto t = Clock::now();
  std::vector<detect::Detection> detections;
  bool detected = false;
  if (current.detections) {
    detections = current.detections->get();
    detected = true;
  } else if (detector && (measured - 1) % options.detect_every == 0) {
    detections = detector->detect(current.left);
    detected = true;
  }
  total.detect_ms += ms_since(t);
  t = Clock::now();
  std::vector<LeftObject> objects;
  if (supplied) {
    const auto it = supplied->by_frame.find(int(measured));
    if (it != supplied->by_frame.end()) objects = it->second;
    bool all_ids = true;
    for (const LeftObject& obj : objects) all_ids &= obj.id >= 0;
    if (!all_ids && tracker) {  // detections without ids: track them
      for (const LeftObject& obj : objects) detections.push_back(obj.detection);
      objects.clear();
      for (const auto& tr : tracker->update(detections, current.left))
        objects.push_back(object_of_track(tr, detections));
    } else if (!all_ids) {
      for (size_t i = 0; i < objects.size(); ++i) objects[i].id = int(i + 1);
    }
  } else if (detected) {
    if (tracker) {
      carried = tracker->update(detections, current.left);
      for (const auto& tr : carried) objects.push_back(object_of_track(tr, detections));
    } else {
      for (size_t i = 0; i < detections.size(); ++i) objects.push_back({int(i + 1), detections[i]});
    }
  } else {
    // Between detection frames the tracks move on with their Kalman velocity.
    for (auto& tr : carried) {
      tr.box_in_image.x += tr.velocity_px_per_frame.x;
      tr.box_in_image.y += tr.velocity_px_per_frame.y;
      objects.push_back(
          {tr.track_id, detect::Detection{tr.box_in_image, tr.class_id, tr.class_name, tr.score}});
    }
  }
  if (detector || pool) {
    const std::vector<std::string>& names = pool ? pool->class_names() : detector->class_names();
    for (LeftObject& obj : objects)
      if (obj.detection.class_name.empty() && obj.detection.class_id >= 0 &&
          size_t(obj.detection.class_id) < names.size())
        obj.detection.class_name = names[size_t(obj.detection.class_id)];
  }
  total.track_ms += ms_since(t);
  return objects;
}

// Each id's median over its last frames, beside this frame's own estimate.
void StereoPipeline::Impl::smooth(std::vector<StereoObject>& objects) {
  if (!smooth_distance) return;
  track::TrackValueSmoother &distance = *smooth_distance, &width = *smooth_width,
                            &height = *smooth_height;
  const int f = int(measured);
  for (StereoObject& obj : objects) {
    if (!obj.estimate || obj.id < 0) continue;
    const auto d = distance.update(obj.id, f, obj.estimate->distance_mm);
    const auto w = width.update(obj.id, f, obj.estimate->width_mm);
    const auto h = height.update(obj.id, f, obj.estimate->height_mm);
    if (d && w && h) obj.smoothed = SizeEstimate{*d, *w, *h};
  }
  distance.forget_stale(f);
  width.forget_stale(f);
  height.forget_stale(f);
}

StereoFrame StereoPipeline::Impl::measure(Ahead current) {
  ++measured;
  StereoFrame frame;
  frame.frame = measured;
  const std::vector<LeftObject> objects = objects_of_frame(current);
  auto t = Clock::now();
  cv::Mat lg, rg;
  cv::cvtColor(current.left, lg, cv::COLOR_BGR2GRAY);
  cv::cvtColor(current.right, rg, cv::COLOR_BGR2GRAY);
  std::vector<cv::Rect2d> boxes;
  boxes.reserve(objects.size());
  for (const LeftObject& obj : objects) boxes.push_back(obj.detection.box_in_image);
  const std::vector<StereoMatch> matches = match_boxes_in_right(lg, rg, boxes, match);
  total.match_ms += ms_since(t);
  t = Clock::now();
  frame.objects = estimate_objects(objects, matches, model, options.disparity);
  smooth(frame.objects);
  total.model_ms += ms_since(t);
  if (options.measure_extent) {
    t = Clock::now();
    auto extents =
        measure_object_extents(lg, rg, boxes, matches, model, principal_point(lg.size()));
    for (size_t i = 0; i < frame.objects.size() && i < extents.size(); ++i)
      frame.objects[i].extent = std::move(extents[i]);
    total.extent_ms += ms_since(t);
  }
  frame.left = std::move(current.left);
  return frame;
}

std::variant<StereoPipeline, PipelineError> StereoPipeline::create(StereoPipelineOptions options) {
  if (auto error = options.validate()) return *error;
  auto impl = std::make_unique<Impl>();
  impl->options = std::move(options);
  Impl& p = *impl;
  p.supplied = std::get_if<SuppliedObjects>(&p.options.objects);
  p.match = p.options.match;
  const auto& calib = p.options.calibration;
  p.rectify = calib && p.options.rectify;
  if (p.options.model) {
    p.model = *p.options.model;
  } else {  // with rectification, the rectified focal length is known at the first frame
    const double f = p.rectify ? std::nan("") : calib->left_camera_matrix.at<double>(0, 0);
    p.model = DistanceModel::pinhole(f, calib->baseline());
  }
  if (p.options.tracker != "none")
    p.tracker = track::make_tracker(*track::builtin_tracker_config(p.options.tracker));
  if (p.options.smooth_window > 0) {
    track::SmootherOptions so;
    so.window = p.options.smooth_window;
    p.smooth_distance.emplace(so);
    p.smooth_width.emplace(so);
    p.smooth_height.emplace(so);
  }
  if (!p.supplied && p.options.detect_workers > 1)
    p.lookahead = std::size_t(p.options.detect_workers) * std::size_t(p.options.detect_every);
  return StereoPipeline(std::move(impl));
}

StereoPipeline::StereoPipeline(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
StereoPipeline::StereoPipeline(StereoPipeline&&) noexcept = default;
StereoPipeline& StereoPipeline::operator=(StereoPipeline&&) noexcept = default;
StereoPipeline::~StereoPipeline() {
  if (!impl_) return;
  for (auto& frame : impl_->ahead)  // detectors still at work read these frames' pixels
    if (frame.detections) frame.detections->wait();
}

std::optional<PipelineError> StereoPipeline::push(const cv::Mat& left_bgr,
                                                  const cv::Mat& right_bgr) {
  Impl& p = *impl_;
  if (p.pushed == 0) {
    if (auto error = p.set_up_first_frame(left_bgr.size())) return error;
  }
  ++p.pushed;
  const auto t = Clock::now();
  Impl::Ahead next;
  if (p.rectifier)
    p.rectifier->rectify(left_bgr, right_bgr, next.left, next.right);
  else
    next = {left_bgr, right_bgr, std::nullopt};
  p.total.rectify_ms += ms_since(t);
  if (p.pool && (p.pushed - 1) % p.options.detect_every == 0)
    next.detections = p.pool->submit(next.left);
  p.ahead.push_back(std::move(next));
  return std::nullopt;
}

void StereoPipeline::finish() {
  impl_->finishing = true;
}

std::optional<StereoFrame> StereoPipeline::next_ready() {
  Impl& p = *impl_;
  if (p.ahead.empty() || (!p.finishing && p.ahead.size() < p.lookahead)) return std::nullopt;
  Impl::Ahead current = std::move(p.ahead.front());
  p.ahead.pop_front();
  return p.measure(std::move(current));
}

const StereoStageTimes& StereoPipeline::total_times() const {
  return impl_->total;
}
long StereoPipeline::frames_measured() const {
  return impl_->measured;
}

}  // namespace camruler::stereo
