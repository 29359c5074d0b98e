#include "camruler/synth/track_sequence.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace camruler::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Reflects a coordinate moving in [0, span] (a triangle wave).
double reflect(double x, double span) {
  if (span <= 0) return 0;
  const double period = 2 * span;
  double m = std::fmod(x, period);
  if (m < 0) m += period;
  return m <= span ? m : period - m;
}

cv::Rect2d intersect(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const double x1 = std::min(a.x + a.width, b.x + b.width);
  const double y1 = std::min(a.y + a.height, b.y + b.height);
  if (x1 <= x0 || y1 <= y0) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

// Visible share of `box` given the occluding rectangles, on a 16 x 16 sample grid.
double visible_share(const cv::Rect2d& box, const cv::Rect2d& image,
                     const std::vector<cv::Rect2d>& occluders) {
  constexpr int n = 16;
  int visible = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const cv::Point2d p(box.x + (i + 0.5) * box.width / n, box.y + (j + 0.5) * box.height / n);
      if (!image.contains(p)) continue;
      bool hidden = false;
      for (const cv::Rect2d& o : occluders) {
        if (o.contains(p)) {
          hidden = true;
          break;
        }
      }
      visible += !hidden;
    }
  }
  return double(visible) / (n * n);
}

}  // namespace

cv::Rect2d TrackSequence::object_in_world(const SequenceObject& o, int frame) const {
  const cv::Rect2d& r = object_region;
  return {r.x + reflect(o.start_in_world.x - r.x + o.velocity.x * frame, r.width - o.size.width),
          r.y + reflect(o.start_in_world.y - r.y + o.velocity.y * frame, r.height - o.size.height),
          o.size.width, o.size.height};
}

TrackSequence make_track_sequence(const TrackSequenceOptions& options, uint64_t seed) {
  TrackSequence seq;
  seq.options = options;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  auto uniform = [&](double a, double b) { return a + (b - a) * u01(rng); };
  std::normal_distribution<double> normal(0, 1);

  const int world_w = options.width + int(2 * options.pan_amplitude_px) + 16;
  const int world_h = options.height + int(2 * options.tilt_amplitude_px) + 16;
  // Background: smooth blobs plus small random shapes, so that corners exist everywhere.
  cv::Mat coarse(world_h / 16 + 2, world_w / 16 + 2, CV_8UC3);
  cv::randu(coarse, cv::Scalar::all(40), cv::Scalar::all(215));
  cv::resize(coarse, seq.background, cv::Size(world_w, world_h), 0, 0, cv::INTER_CUBIC);
  for (int k = 0; k < world_w * world_h / 900; ++k) {
    const cv::Point c(int(uniform(0, world_w)), int(uniform(0, world_h)));
    const cv::Scalar color(uniform(0, 255), uniform(0, 255), uniform(0, 255));
    const int r = int(uniform(2, 7));
    if (k % 2) {
      cv::circle(seq.background, c, r, color, cv::FILLED, cv::LINE_AA);
    } else {
      cv::rectangle(seq.background, cv::Rect(c.x, c.y, r * 2, r), color, cv::FILLED);
    }
  }
  // Objects move within the part of the scene that every frame sees (the camera pans by twice
  // the amplitude, the shake adds a few pixels), so they leave the truth only by occlusion.
  const double margin = 3 * options.shake_px;
  seq.object_region = {2 * options.pan_amplitude_px + 8 + margin,
                       2 * options.tilt_amplitude_px + 8 + margin,
                       std::max(1.0, options.width - 2 * options.pan_amplitude_px - 2 * margin),
                       std::max(1.0, options.height - 2 * options.tilt_amplitude_px - 2 * margin)};
  for (int p = 0; p < options.pillars; ++p) {
    const double w = uniform(options.min_pillar_px, options.max_pillar_px);
    seq.pillars_in_world.push_back(
        {uniform(seq.object_region.x, seq.object_region.x + seq.object_region.width - w), 0, w,
         double(world_h)});
  }
  for (int i = 0; i < options.objects; ++i) {
    SequenceObject o;
    o.id = i + 1;
    o.size = {uniform(options.min_size_px, options.max_size_px),
              uniform(options.min_size_px, options.max_size_px)};
    o.start_in_world = {
        uniform(seq.object_region.x, seq.object_region.x + seq.object_region.width - o.size.width),
        uniform(seq.object_region.y,
                seq.object_region.y + seq.object_region.height - o.size.height)};
    const double speed = uniform(options.min_speed_px, options.max_speed_px);
    // Mostly horizontal motion, so objects cross each other and the pillars.
    const double angle = uniform(-0.6, 0.6) + (u01(rng) < 0.5 ? 0 : kPi);
    o.velocity = {speed * std::cos(angle), speed * std::sin(angle)};
    o.depth = u01(rng);
    o.bgr = cv::Scalar(uniform(0, 255), uniform(0, 255), uniform(0, 255));
    seq.objects.push_back(o);
  }
  const cv::Rect2d image(0, 0, options.width, options.height);
  std::vector<const SequenceObject*> by_depth;
  for (const SequenceObject& o : seq.objects) by_depth.push_back(&o);
  std::sort(by_depth.begin(), by_depth.end(),
            [](const SequenceObject* a, const SequenceObject* b) { return a->depth < b->depth; });
  for (int f = 0; f < options.frames; ++f) {
    TrackSequenceFrame frame;
    frame.camera_offset = {
        options.pan_amplitude_px * (1 + std::sin(2 * kPi * f / options.pan_period_frames)) + 8 +
            options.shake_px * normal(rng),
        options.tilt_amplitude_px * (1 + std::sin(2 * kPi * f / options.tilt_period_frames)) + 8 +
            options.shake_px * normal(rng)};
    std::vector<cv::Rect2d> occluders;
    for (const cv::Rect2d& p : seq.pillars_in_world)
      occluders.push_back(p - cv::Point2d(frame.camera_offset));
    for (const SequenceObject* o : by_depth) {  // nearest first
      const cv::Rect2d box = seq.object_in_world(*o, f) - frame.camera_offset;
      const double vis = visible_share(box, image, occluders);
      occluders.push_back(box);
      if (vis < options.min_visibility) continue;
      frame.objects.push_back({o->id, intersect(box, image), vis});
    }
    std::sort(frame.objects.begin(), frame.objects.end(),
              [](const TruthBox& a, const TruthBox& b) { return a.id < b.id; });
    seq.frames.push_back(std::move(frame));
  }
  return seq;
}

cv::Mat render_track_frame(const TrackSequence& seq, int f) {
  const TrackSequenceOptions& opt = seq.options;
  const cv::Point2d cam = seq.frames.at(size_t(f)).camera_offset;
  cv::Mat image;
  const cv::Matx23d image_from_world(1, 0, -cam.x, 0, 1, -cam.y);
  cv::warpAffine(seq.background, image, image_from_world, cv::Size(opt.width, opt.height),
                 cv::INTER_LINEAR, cv::BORDER_REFLECT);
  constexpr int kShift = 4;  // sub-pixel drawing
  auto fixed = [](double v) { return int(std::lround(v * (1 << kShift))); };
  std::vector<const SequenceObject*> by_depth;
  for (const SequenceObject& o : seq.objects) by_depth.push_back(&o);
  std::sort(by_depth.begin(), by_depth.end(),
            [](const SequenceObject* a, const SequenceObject* b) { return a->depth > b->depth; });
  for (const SequenceObject* o : by_depth) {  // farthest first
    const cv::Rect2d b = seq.object_in_world(*o, f) - cam;
    const cv::Point p0(fixed(b.x), fixed(b.y)), p1(fixed(b.x + b.width), fixed(b.y + b.height));
    cv::rectangle(image, p0, p1, o->bgr, cv::FILLED, cv::LINE_AA, kShift);
    const cv::Point q0(fixed(b.x + b.width * 0.25), fixed(b.y + b.height * 0.3));
    const cv::Point q1(fixed(b.x + b.width * 0.75), fixed(b.y + b.height * 0.55));
    cv::rectangle(image, q0, q1, cv::Scalar(255, 255, 255) - o->bgr, cv::FILLED, cv::LINE_AA,
                  kShift);
  }
  for (const cv::Rect2d& p : seq.pillars_in_world) {
    const cv::Rect2d b = p - cam;
    cv::rectangle(image, cv::Point(fixed(b.x), fixed(b.y)),
                  cv::Point(fixed(b.x + b.width), fixed(b.y + b.height)), cv::Scalar(70, 80, 90),
                  cv::FILLED, cv::LINE_AA, kShift);
    for (double y = b.y + 10; y < b.y + b.height; y += 37)  // bands: the pillar has corners
      cv::rectangle(image, cv::Point(fixed(b.x), fixed(y)),
                    cv::Point(fixed(b.x + b.width), fixed(y + 8)), cv::Scalar(150, 160, 170),
                    cv::FILLED, cv::LINE_AA, kShift);
  }
  return image;
}

std::vector<std::vector<SimulatedDetection>> sequence_detections(const TrackSequence& seq,
                                                                 const DetectionNoise& noise,
                                                                 uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> normal(0, 1);
  const bool noisy = noise.drop_rate > 0 || noise.jitter_px > 0 || noise.false_positive_rate > 0;
  std::vector<std::vector<SimulatedDetection>> out(seq.frames.size());
  const double w = seq.options.width, h = seq.options.height;
  for (size_t f = 0; f < seq.frames.size(); ++f) {
    for (const TruthBox& t : seq.frames[f].objects) {
      if (u01(rng) < noise.drop_rate) continue;
      SimulatedDetection d;
      d.truth_id = t.id;
      cv::Rect2d b = t.box_in_image;
      if (noise.jitter_px > 0) {
        double x0 = b.x + noise.jitter_px * normal(rng), y0 = b.y + noise.jitter_px * normal(rng);
        double x1 = b.x + b.width + noise.jitter_px * normal(rng);
        double y1 = b.y + b.height + noise.jitter_px * normal(rng);
        x0 = std::clamp(x0, 0.0, w), x1 = std::clamp(x1, 0.0, w);
        y0 = std::clamp(y0, 0.0, h), y1 = std::clamp(y1, 0.0, h);
        if (x1 - x0 < 2 || y1 - y0 < 2) continue;
        b = {x0, y0, x1 - x0, y1 - y0};
      }
      d.box_in_image = b;
      d.score = noisy ? float(std::clamp(0.15 + 0.8 * t.visibility + 0.05 * normal(rng), 0.05, 1.0))
                      : float(noise.exact_score);
      out[f].push_back(d);
    }
    // False positives: on average false_positive_rate per true object of the frame.
    const double expected = noise.false_positive_rate * double(seq.frames[f].objects.size());
    std::poisson_distribution<int> count(expected > 0 ? expected : 1e-9);
    const int n = expected > 0 ? count(rng) : 0;
    for (int k = 0; k < n; ++k) {
      const double bw =
          seq.options.min_size_px + (seq.options.max_size_px - seq.options.min_size_px) * u01(rng);
      const double bh =
          seq.options.min_size_px + (seq.options.max_size_px - seq.options.min_size_px) * u01(rng);
      SimulatedDetection d;
      d.box_in_image = {u01(rng) * (w - bw), u01(rng) * (h - bh), bw, bh};
      d.score = float(0.1 + 0.4 * u01(rng));
      out[f].push_back(d);
    }
  }
  return out;
}

}  // namespace camruler::synth
