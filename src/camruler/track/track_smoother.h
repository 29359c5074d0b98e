// Per-track smoothing of a measured quantity (a distance, a size) over the frames of a track, so
// that `camruler stereo run` and video measurement report a steadier value per object ID.
//
//   TrackValueSmoother distance({.window = 9});
//   for (const TrackedObject& o : tracker->update(dets, frame)) {
//     double d = measure_distance(o);                        // noisy per-frame value
//     double steady = distance.update(o.track_id, frame_no, d);
//   }
//   distance.forget_stale(frame_no);  // drop tracks not seen for forget_after_frames
//
// The median of the last `window` values resists single-frame outliers (a bad stereo match);
// the mean is smoother when errors are Gaussian. Non-finite values are ignored.
#pragma once

#include <deque>
#include <map>
#include <optional>

namespace camruler::track {

struct SmootherOptions {
  enum class Method { kMedian, kMean };
  int window = 9;  // values kept per track (>= 1)
  Method method = Method::kMedian;
  int forget_after_frames = 90;  // forget_stale() drops tracks unseen for longer
};

class TrackValueSmoother {
 public:
  explicit TrackValueSmoother(SmootherOptions options = {});
  // Adds this frame's value of a track and returns its smoothed value (nullopt while the track
  // has no finite value yet).
  std::optional<double> update(int track_id, int frame, double value);
  // The current smoothed value, without adding one.
  std::optional<double> value(int track_id) const;
  int samples(int track_id) const;  // values currently in the track's window
  void forget_stale(int frame);
  std::size_t tracks() const { return tracks_.size(); }

 private:
  struct History {
    std::deque<double> values;
    int last_frame = 0;
  };
  std::optional<double> smoothed(const History& h) const;
  SmootherOptions options_;
  std::map<int, History> tracks_;
};

}  // namespace camruler::track
