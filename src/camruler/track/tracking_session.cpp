#include "camruler/track/tracking_session.h"

#include <algorithm>
#include <chrono>

namespace camruler::track {

TrackingSession::TrackingSession(const TrackerConfig& config) : tracker_(make_tracker(config)) {}

std::vector<TrackedObject> TrackingSession::update(const std::vector<detect::Detection>& detections,
                                                   const cv::Mat& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<TrackedObject> objects = tracker_->update(detections, frame);
  update_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++frames_;
  for (const TrackedObject& o : objects) highest_id_ = std::max(highest_id_, o.track_id);
  return objects;
}

double TrackingSession::mean_update_ms() const {
  return frames_ > 0 ? 1000 * update_s_ / frames_ : 0.0;
}

}  // namespace camruler::track
