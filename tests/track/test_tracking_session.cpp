// One tracker run with its summary figures (track/tracking_session.h).
#include "camruler/track/tracking_session.h"

#include <gtest/gtest.h>

namespace camruler::track {
namespace {

TEST(TrackingSession, CountsFramesAndTheHighestTrackId) {
  TrackingSession session(TrackerConfig::bytetrack());
  EXPECT_EQ(session.mean_update_ms(), 0.0);
  detect::Detection a, b;
  a.box_in_image = cv::Rect2d(10, 10, 40, 40);
  b.box_in_image = cv::Rect2d(200, 100, 40, 60);
  a.score = b.score = 0.9f;
  session.update({a}, cv::Mat());
  session.update({a, b}, cv::Mat());
  const auto objects = session.update({a, b}, cv::Mat());
  EXPECT_EQ(session.frames(), 3);
  EXPECT_EQ(objects.size(), 2u);
  EXPECT_EQ(session.highest_track_id(), 2);
  EXPECT_GE(session.mean_update_ms(), 0.0);
}

}  // namespace
}  // namespace camruler::track
