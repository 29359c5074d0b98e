// One tracker run over a video or a detection file (`camruler track`): the tracker, and what its
// summary line reports: frames seen, the highest track ID handed out and the mean time of an
// update.
//
//   TrackingSession session(config);
//   for (each frame) write(session.update(detections, frame));
//   log(session.frames(), session.highest_track_id(), session.mean_update_ms());
#pragma once

#include "camruler/track/tracker.h"

#include <memory>
#include <vector>

namespace camruler::track {

class TrackingSession {
 public:
  explicit TrackingSession(const TrackerConfig& config);

  // The tracker's update for one frame (`frame` may be empty when there is no video).
  std::vector<TrackedObject> update(const std::vector<detect::Detection>& detections,
                                    const cv::Mat& frame);

  int frames() const { return frames_; }
  int highest_track_id() const { return highest_id_; }
  double mean_update_ms() const;  // 0 before the first frame

 private:
  std::unique_ptr<MultiObjectTracker> tracker_;
  int frames_ = 0;
  int highest_id_ = 0;
  double update_s_ = 0;
};

}  // namespace camruler::track
