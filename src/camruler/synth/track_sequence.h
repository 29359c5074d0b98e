// Generated video sequences for multi-object tracking, with ground-truth identities: objects
// moving at constant velocity over a textured background, crossing each other (the nearer one
// occludes), passing behind static pillars, seen by a panning and shaking camera.
//
//   TrackSequence seq = make_track_sequence(TrackSequenceOptions{}, 7);
//   for (int f = 0; f < seq.frame_count(); ++f) {
//     cv::Mat bgr = render_track_frame(seq, f);           // what the camera sees
//     const TrackSequenceFrame& truth = seq.frames[f];    // boxes and IDs of visible objects
//   }
//   auto dets = sequence_detections(seq, DetectionNoise::noisy(), 3);  // a simulated detector
//
// Scene ("world") pixels are image pixels shifted by the camera offset: the camera only
// translates, so image = world - camera_offset. Frames are 0-based here; MOT files are 1-based.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace camruler::synth {

struct TrackSequenceOptions {
  int width = 640, height = 480;
  int frames = 300;
  int objects = 8;
  double min_size_px = 26, max_size_px = 50;      // object width and height
  double min_speed_px = 1.5, max_speed_px = 3.5;  // per frame, in the scene
  int pillars = 3;                                // static occluders in front of the objects
  double min_pillar_px = 16, max_pillar_px = 36;
  double pan_amplitude_px = 70;  // camera: sinusoidal pan in x ...
  double pan_period_frames = 60;
  double tilt_amplitude_px = 25;  // ... and in y
  double tilt_period_frames = 90;
  double shake_px = 1.5;        // plus independent jitter (standard deviation)
  double min_visibility = 0.5;  // less visible objects are not in the truth
};

struct TruthBox {
  int id = 0;               // >= 1
  cv::Rect2d box_in_image;  // clipped to the image
  double visibility = 1;    // visible share of the whole box (occlusion and image border)
};

struct TrackSequenceFrame {
  std::vector<TruthBox> objects;  // visibility >= min_visibility only
  cv::Point2d camera_offset;      // world position of the image's top-left corner
};

struct SequenceObject {
  int id = 0;
  cv::Point2d start_in_world;  // top-left corner at frame 0
  cv::Point2d velocity;        // px per frame (reflected at the scene border)
  cv::Size2d size;
  double depth = 0;  // smaller is nearer the camera
  cv::Scalar bgr;
};

struct TrackSequence {
  TrackSequenceOptions options;
  std::vector<TrackSequenceFrame> frames;
  std::vector<SequenceObject> objects;
  std::vector<cv::Rect2d> pillars_in_world;
  cv::Mat background;        // world texture, CV_8UC3
  cv::Rect2d object_region;  // objects move (and reflect) inside this world rectangle
  int frame_count() const { return int(frames.size()); }
  // Object box in the world at a frame (before clipping and occlusion).
  cv::Rect2d object_in_world(const SequenceObject& object, int frame) const;
};

TrackSequence make_track_sequence(const TrackSequenceOptions& options, uint64_t seed);

// The camera image of frame `frame` (BGR, options.width x options.height).
cv::Mat render_track_frame(const TrackSequence& sequence, int frame);

struct DetectionNoise {
  double drop_rate = 0;            // share of true detections removed
  double jitter_px = 0;            // standard deviation added to each box edge
  double false_positive_rate = 0;  // false positives as a share of the true detections
  double exact_score = 0.9;        // score of true detections without noise
  static DetectionNoise exact() { return {}; }
  // The noisy detector: 10% dropped, 3 px jitter, 5% false positives.
  static DetectionNoise noisy() { return {0.10, 3.0, 0.05, 0.9}; }
};

struct SimulatedDetection {
  cv::Rect2d box_in_image;
  float score = 0;
  int truth_id = -1;  // -1: false positive
};

// One detection list per frame. With noise, true scores fall with visibility (0.5..1 ->
// about 0.55..0.95, so some enter ByteTrack's second association) and false positives score
// 0.1..0.5.
std::vector<std::vector<SimulatedDetection>> sequence_detections(const TrackSequence& sequence,
                                                                 const DetectionNoise& noise,
                                                                 uint64_t seed);

}  // namespace camruler::synth
