// Multi-object tracking by detection: ByteTrack and BoT-SORT, behind one small interface, so
// that every detected object keeps one ID across the frames of a video.
//
//   camruler::track::TrackerConfig config = camruler::track::TrackerConfig::botsort();
//   std::unique_ptr<camruler::track::MultiObjectTracker> tracker = make_tracker(config);
//   for (each frame) {
//     std::vector<camruler::detect::Detection> detections = detector.detect(frame);
//     for (const TrackedObject& object : tracker->update(detections, frame)) {
//       // object.track_id is stable over time; object.detection_index says which detection
//       // of this frame it was matched to.
//     }
//   }
//
// The algorithms follow Ultralytics' ultralytics/trackers (byte_tracker.py, bot_sort.py), which
// follow ByteTrack (Zhang et al., ECCV 2022) and BoT-SORT (Aharon et al., 2022). The parameters
// and their defaults are those of Ultralytics' bytetrack.yaml and botsort.yaml (see
// tracker_config.h). Appearance re-identification (with_reid) is not implemented yet; it would
// come behind this same interface.
#pragma once

#include "camruler/detect/detector.h"
#include "camruler/track/tracker_config.h"

#include <opencv2/core.hpp>

#include <memory>
#include <string>
#include <vector>

namespace camruler::track {

// tentative: started by an unmatched detection, not yet confirmed by a second match (not
// reported); confirmed: matched in this frame (reported); lost: unmatched for up to
// max_frames_lost frames, its prediction still matched against new detections; removed: gone.
enum class TrackState { kTentative, kConfirmed, kLost, kRemoved };

struct TrackedObject {
  int track_id = 0;         // >= 1, unique within one tracker instance (reset() restarts at 1)
  cv::Rect2d box_in_image;  // Kalman-filtered box in image pixels (x, y = top-left corner)
  float score = 0;          // score of the detection matched in this frame
  int class_id = 0;         // class of the detection matched in this frame
  std::string class_name;
  int detection_index = -1;           // index into this frame's detections of the matched detection
  int start_frame = 0;                // 1-based frame number at which the track started
  int frames_tracked = 0;             // frames since the track was (re)activated
  cv::Point2d velocity_px_per_frame;  // Kalman velocity of the box centre (after camera motion
                                      // compensation for BoT-SORT)
};

class MultiObjectTracker {
 public:
  virtual ~MultiObjectTracker() = default;
  // Advances by one frame. `frame` (BGR or gray) is used for camera-motion compensation by
  // BoT-SORT with gmc_method sparseOptFlow; pass an empty Mat to skip compensation for this
  // frame (ByteTrack ignores it). Returns the confirmed tracks matched in this frame.
  virtual std::vector<TrackedObject> update(const std::vector<detect::Detection>& detections,
                                            const cv::Mat& frame) = 0;
  // Forgets all tracks; the next update is frame 1 and track IDs restart at 1.
  virtual void reset() = 0;
  virtual const TrackerConfig& config() const = 0;
  virtual int frame_count() const = 0;  // frames seen since construction or reset()
};

// ByteTrack or BoT-SORT according to config.tracker_type.
std::unique_ptr<MultiObjectTracker> make_tracker(const TrackerConfig& config);

}  // namespace camruler::track
