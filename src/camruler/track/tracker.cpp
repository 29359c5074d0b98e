// ByteTrack and BoT-SORT, following the update step of Ultralytics' byte_tracker.py (BYTETracker)
// and bot_sort.py (BOTSORT) step by step; comments name those steps. Tracks are owned by value in
// one vector; removed tracks are erased at the end of the frame instead of being kept in a list.
#include "camruler/track/tracker.h"

#include "camruler/track/box_cost.h"
#include "camruler/track/camera_motion.h"
#include "camruler/track/kalman_filter.h"
#include "camruler/track/linear_assignment.h"

#include <algorithm>

namespace camruler::track {

namespace {

struct Track {
  int id = 0;
  KalmanBoxFilter::State kf;
  TrackState state = TrackState::kTentative;
  float score = 0;
  int class_id = 0;
  std::string class_name;
  int detection_index = -1;
  int last_frame = 0;  // Ultralytics' frame_id / end_frame: last frame with a match
  int start_frame = 0;
  int tracklet_len = 0;
};

class ByteTrackFamily final : public MultiObjectTracker {
 public:
  explicit ByteTrackFamily(const TrackerConfig& config)
      : config_(config),
        kf_(config.tracker_type == TrackerType::kBotSort
                ? KalmanBoxFilter::Parameterization::kXYWH
                : KalmanBoxFilter::Parameterization::kXYAH) {}

  std::vector<TrackedObject> update(const std::vector<detect::Detection>& detections,
                                    const cv::Mat& frame) override;
  void reset() override {
    tracks_.clear();
    frame_id_ = 0;
    next_id_ = 1;
    cmc_.reset();
  }
  const TrackerConfig& config() const override { return config_; }
  int frame_count() const override { return frame_id_; }

 private:
  bool botsort() const { return config_.tracker_type == TrackerType::kBotSort; }
  cv::Rect2d box(const Track& t) const { return kf_.box_from_state(t.kf); }
  void take_detection(Track& t, const detect::Detection& d, int index) {
    t.score = d.score;
    t.class_id = d.class_id;
    t.class_name = d.class_name;
    t.detection_index = index;
    t.last_frame = frame_id_;
  }
  // STrack.update: a confirmed (or tentative) track matched again.
  void update_track(Track& t, const detect::Detection& d, int index) {
    kf_.update(t.kf, kf_.measurement_from_box(d.box_in_image));
    ++t.tracklet_len;
    t.state = TrackState::kConfirmed;
    take_detection(t, d, index);
  }
  // STrack.re_activate: a lost track found again, same ID.
  void reactivate_track(Track& t, const detect::Detection& d, int index) {
    kf_.update(t.kf, kf_.measurement_from_box(d.box_in_image));
    t.tracklet_len = 0;
    t.state = TrackState::kConfirmed;
    take_detection(t, d, index);
  }
  // Cost of tracks x detections: 1 - IoU, score-fused where fuse_score (get_dists).
  CostMatrix costs(const std::vector<int>& track_idx, const std::vector<int>& det_idx,
                   const std::vector<detect::Detection>& dets, bool fuse) const {
    std::vector<cv::Rect2d> tb, db;
    std::vector<float> scores;
    tb.reserve(track_idx.size());
    for (int i : track_idx) tb.push_back(box(tracks_[i]));
    for (int j : det_idx) {
      db.push_back(dets[j].box_in_image);
      scores.push_back(dets[j].score);
    }
    CostMatrix c = iou_distance(tb, db);
    if (fuse) fuse_score(c, scores);
    return c;
  }

  TrackerConfig config_;
  KalmanBoxFilter kf_;
  CameraMotionEstimator cmc_;
  std::vector<Track> tracks_;
  int frame_id_ = 0;
  int next_id_ = 1;
};

std::vector<TrackedObject> ByteTrackFamily::update(const std::vector<detect::Detection>& dets,
                                                   const cv::Mat& frame) {
  ++frame_id_;
  // Split detections by score.
  std::vector<int> high, second;
  for (int j = 0; j < int(dets.size()); ++j) {
    // Compared in float, as Ultralytics compares float32 scores (0.1f is not above 0.1).
    const float s = dets[j].score;
    if (s >= float(config_.track_high_thresh)) {
      high.push_back(j);
    } else if (s > float(config_.track_low_thresh)) {
      second.push_back(j);
    }
  }
  // Step 1: unconfirmed (tentative) tracks apart; the pool is confirmed + lost tracks.
  std::vector<int> unconfirmed, pool;
  for (int i = 0; i < int(tracks_.size()); ++i) {
    if (tracks_[i].state == TrackState::kTentative) {
      unconfirmed.push_back(i);
    } else {
      pool.push_back(i);
    }
  }
  // Step 2: predict the pool (lost tracks stop growing: their size velocity is zeroed).
  for (int i : pool) {
    Track& t = tracks_[i];
    if (t.state != TrackState::kConfirmed) {
      t.kf.mean[7] = 0;
      if (botsort()) t.kf.mean[6] = 0;
    }
    kf_.predict(t.kf);
  }
  if (botsort() && config_.gmc_method == GmcMethod::kSparseOptFlow && !frame.empty()) {
    const CameraMotionReport motion = cmc_.apply(frame);
    if (motion.estimated) {
      for (int i : pool) kf_.apply_affine(tracks_[i].kf, motion.current_from_previous);
      for (int i : unconfirmed) kf_.apply_affine(tracks_[i].kf, motion.current_from_previous);
    }
  }
  // First association: pool x high-score detections.
  AssignmentResult first =
      linear_assignment(costs(pool, high, dets, config_.fuse_score), config_.match_thresh);
  for (auto [r, c] : first.matches) {
    Track& t = tracks_[pool[r]];
    if (t.state == TrackState::kConfirmed) {
      update_track(t, dets[high[c]], high[c]);
    } else {
      reactivate_track(t, dets[high[c]], high[c]);
    }
  }
  // Step 3: second association, the still-unmatched confirmed tracks x low-score detections,
  // plain IoU, threshold 0.5.
  std::vector<int> remaining;
  for (int r : first.unmatched_rows)
    if (tracks_[pool[r]].state == TrackState::kConfirmed) remaining.push_back(pool[r]);
  AssignmentResult second_match = linear_assignment(costs(remaining, second, dets, false), 0.5);
  for (auto [r, c] : second_match.matches)
    update_track(tracks_[remaining[r]], dets[second[c]], second[c]);
  for (int r : second_match.unmatched_rows) tracks_[remaining[r]].state = TrackState::kLost;
  // Unconfirmed tracks x the high-score detections left over, threshold 0.7.
  std::vector<int> left;
  for (int c : first.unmatched_cols) left.push_back(high[c]);
  AssignmentResult third =
      linear_assignment(costs(unconfirmed, left, dets, config_.fuse_score), 0.7);
  for (auto [r, c] : third.matches) update_track(tracks_[unconfirmed[r]], dets[left[c]], left[c]);
  for (int r : third.unmatched_rows) tracks_[unconfirmed[r]].state = TrackState::kRemoved;
  // Step 4: new tentative tracks (confirmed at once in the very first frame).
  const size_t before_new = tracks_.size();
  for (int c : third.unmatched_cols) {
    const detect::Detection& d = dets[left[c]];
    if (d.score < float(config_.new_track_thresh)) continue;
    Track t;
    t.id = next_id_++;
    t.kf = kf_.initiate(kf_.measurement_from_box(d.box_in_image));
    t.state = frame_id_ == 1 ? TrackState::kConfirmed : TrackState::kTentative;
    t.start_frame = frame_id_;
    take_detection(t, d, left[c]);
    tracks_.push_back(std::move(t));
  }
  // Step 5: lost tracks past the buffer are removed (those lost in this frame are not).
  const int max_lost = config_.max_frames_lost();
  for (size_t i = 0; i < before_new; ++i) {
    Track& t = tracks_[i];
    if (t.state == TrackState::kLost && frame_id_ - t.last_frame > max_lost)
      t.state = TrackState::kRemoved;
  }
  // remove_duplicate_stracks: a tracked and a lost track on the same object (IoU > 0.85): the
  // younger one goes.
  std::vector<int> active, lost;
  for (int i = 0; i < int(tracks_.size()); ++i) {
    if (tracks_[i].state == TrackState::kLost) {
      lost.push_back(i);
    } else if (tracks_[i].state != TrackState::kRemoved) {
      active.push_back(i);
    }
  }
  std::vector<char> drop(tracks_.size(), 0);
  for (int a : active) {
    for (int l : lost) {
      if (1.0 - box_iou(box(tracks_[a]), box(tracks_[l])) >= 0.15) continue;
      const int age_a = tracks_[a].last_frame - tracks_[a].start_frame;
      const int age_l = tracks_[l].last_frame - tracks_[l].start_frame;
      drop[age_a > age_l ? l : a] = 1;
    }
  }
  std::vector<Track> kept;
  kept.reserve(tracks_.size());
  for (size_t i = 0; i < tracks_.size(); ++i)
    if (!drop[i] && tracks_[i].state != TrackState::kRemoved) kept.push_back(std::move(tracks_[i]));
  tracks_ = std::move(kept);

  std::vector<TrackedObject> out;
  for (const Track& t : tracks_) {
    if (t.state != TrackState::kConfirmed) continue;
    TrackedObject o;
    o.track_id = t.id;
    o.box_in_image = box(t);
    o.score = t.score;
    o.class_id = t.class_id;
    o.class_name = t.class_name;
    o.detection_index = t.detection_index;
    o.start_frame = t.start_frame;
    o.frames_tracked = t.tracklet_len;
    o.velocity_px_per_frame = {t.kf.mean[4], t.kf.mean[5]};
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace

std::unique_ptr<MultiObjectTracker> make_tracker(const TrackerConfig& config) {
  return std::make_unique<ByteTrackFamily>(config);
}

}  // namespace camruler::track
