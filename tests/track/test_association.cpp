// The association stages of ByteTrack / BoT-SORT, observed through the tracker's output.
#include "camruler/track/tracker.h"

#include <gtest/gtest.h>

#include <map>

namespace camruler::track {
namespace {

detect::Detection det(double x, double y, double w, double h, float score) {
  detect::Detection d;
  d.box_in_image = {x, y, w, h};
  d.score = score;
  d.class_name = "object";
  return d;
}

std::map<int, int> ids_by_detection(const std::vector<TrackedObject>& objects) {
  std::map<int, int> m;
  for (const TrackedObject& o : objects) m[o.detection_index] = o.track_id;
  return m;
}

class Association : public ::testing::TestWithParam<TrackerType> {
 protected:
  TrackerConfig config() const {
    return GetParam() == TrackerType::kByteTrack ? TrackerConfig::bytetrack()
                                                 : TrackerConfig::botsort();
  }
};

TEST_P(Association, FirstFrameTracksAreConfirmedLaterOnesAfterASecondMatch) {
  auto tracker = make_tracker(config());
  auto out = tracker->update({det(10, 10, 40, 40, 0.9f)}, {});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].track_id, 1);
  // A new object in frame 2 is tentative: not reported until it is matched again.
  out = tracker->update({det(12, 10, 40, 40, 0.9f), det(200, 200, 40, 40, 0.9f)}, {});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].track_id, 1);
  out = tracker->update({det(14, 10, 40, 40, 0.9f), det(201, 200, 40, 40, 0.9f)}, {});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(ids_by_detection(out)[0], 1);
  EXPECT_EQ(ids_by_detection(out)[1], 2);
}

TEST_P(Association, TentativeTrackUnmatchedOnceIsRemoved) {
  auto tracker = make_tracker(config());
  tracker->update({det(10, 10, 40, 40, 0.9f)}, {});
  tracker->update({det(10, 10, 40, 40, 0.9f), det(300, 300, 40, 40, 0.9f)}, {});  // tentative
  tracker->update({det(10, 10, 40, 40, 0.9f)}, {});                               // not matched
  const auto out = tracker->update({det(10, 10, 40, 40, 0.9f), det(300, 300, 40, 40, 0.9f)}, {});
  ASSERT_EQ(out.size(), 1u) << "the returning detection starts a new tentative track";
  EXPECT_EQ(out[0].track_id, 1);
}

TEST_P(Association, LowScoreDetectionKeepsATrackInTheSecondStage) {
  auto tracker = make_tracker(config());
  tracker->update({det(100, 100, 50, 50, 0.9f)}, {});
  tracker->update({det(102, 100, 50, 50, 0.9f)}, {});
  // 0.2 is between track_low_thresh (0.1) and track_high_thresh (0.25): second association.
  auto out = tracker->update({det(104, 100, 50, 50, 0.2f)}, {});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].track_id, 1);
  EXPECT_FLOAT_EQ(out[0].score, 0.2f);
  // At or below track_low_thresh a detection is ignored: the track is lost (not reported).
  out = tracker->update({det(106, 100, 50, 50, 0.1f)}, {});
  EXPECT_TRUE(out.empty());
}

TEST_P(Association, LowScoreDetectionDoesNotStartATrack) {
  auto tracker = make_tracker(config());
  tracker->update({}, {});
  for (int f = 0; f < 5; ++f) EXPECT_TRUE(tracker->update({det(50, 50, 30, 30, 0.2f)}, {}).empty());
  // Below new_track_thresh (0.25) but above track_high_thresh is impossible with the defaults;
  // with new_track_thresh raised, a high-score detection under it is not tracked either.
  TrackerConfig c = config();
  c.new_track_thresh = 0.6;
  auto strict = make_tracker(c);
  strict->update({}, {});
  for (int f = 0; f < 3; ++f) EXPECT_TRUE(strict->update({det(50, 50, 30, 30, 0.5f)}, {}).empty());
}

TEST_P(Association, SecondStageNeedsHalfIoU) {
  auto tracker = make_tracker(config());
  tracker->update({det(100, 100, 50, 50, 0.9f)}, {});
  tracker->update({det(100, 100, 50, 50, 0.9f)}, {});
  // Shifted by 30 px: IoU = 20*50 / (2*2500 - 1000) = 0.25 < 0.5.
  EXPECT_TRUE(tracker->update({det(130, 100, 50, 50, 0.2f)}, {}).empty());
}

TEST_P(Association, LostTrackIsRecoveredWithinTheBufferOnly) {
  TrackerConfig c = config();
  c.track_buffer = 10;
  auto tracker = make_tracker(c);
  double x = 100;
  for (int f = 0; f < 10; ++f, x += 3) tracker->update({det(x, 100, 40, 40, 0.9f)}, {});
  for (int f = 0; f < 8; ++f, x += 3) EXPECT_TRUE(tracker->update({}, {}).empty());
  auto out = tracker->update({det(x, 100, 40, 40, 0.9f)}, {});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].track_id, 1) << "re-found at its predicted position after 8 frames";
  x += 3;
  for (int f = 0; f < 12; ++f, x += 3) tracker->update({}, {});
  out = tracker->update({det(x, 100, 40, 40, 0.9f)}, {});
  EXPECT_TRUE(out.empty()) << "after 12 > 10 frames the track is gone; a new one is tentative";
  out = tracker->update({det(x + 3, 100, 40, 40, 0.9f)}, {});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].track_id, 2);
}

TEST_P(Association, CrossingObjectsKeepTheirIds) {
  auto tracker = make_tracker(config());
  for (int f = 0; f < 60; ++f) {
    // Two boxes crossing at frame 30, in opposite directions, slightly apart vertically.
    const auto out = tracker->update(
        {det(40 + 4 * f, 100, 40, 40, 0.9f), det(280 - 4 * f, 110, 40, 40, 0.8f)}, {});
    ASSERT_EQ(out.size(), 2u) << "frame " << f;
    const auto ids = ids_by_detection(out);
    EXPECT_EQ(ids.at(0), 1) << "frame " << f;
    EXPECT_EQ(ids.at(1), 2) << "frame " << f;
  }
}

TEST_P(Association, FuseScoreMakesWeakDetectionsNeedMoreOverlap) {
  // IoU 0.3 with the prediction: cost 0.7 <= match_thresh 0.8 plain, but fused with score 0.5
  // it is 1 - 0.3 * 0.5 = 0.85 > 0.8.
  for (bool fuse : {false, true}) {
    TrackerConfig c = config();
    c.fuse_score = fuse;
    auto tracker = make_tracker(c);
    tracker->update({det(0, 0, 100, 100, 0.9f)}, {});
    tracker->update({det(0, 0, 100, 100, 0.9f)}, {});
    // Same height, shifted: IoU = (100-s)/(100+s) = 0.3 at s = 53.85.
    const auto out = tracker->update({det(53.85, 0, 100, 100, 0.5f)}, {});
    if (fuse) {
      EXPECT_TRUE(out.empty());
    } else {
      ASSERT_EQ(out.size(), 1u);
      EXPECT_EQ(out[0].track_id, 1);
    }
  }
}

TEST_P(Association, ResetRestartsIds) {
  auto tracker = make_tracker(config());
  tracker->update({det(10, 10, 40, 40, 0.9f), det(100, 10, 40, 40, 0.9f)}, {});
  EXPECT_EQ(tracker->frame_count(), 1);
  tracker->reset();
  EXPECT_EQ(tracker->frame_count(), 0);
  const auto out = tracker->update({det(300, 10, 40, 40, 0.9f)}, {});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].track_id, 1);
}

INSTANTIATE_TEST_SUITE_P(Trackers, Association,
                         ::testing::Values(TrackerType::kByteTrack, TrackerType::kBotSort),
                         [](const auto& info) {
                           return std::string(tracker_type_name(info.param));
                         });

}  // namespace
}  // namespace camruler::track
