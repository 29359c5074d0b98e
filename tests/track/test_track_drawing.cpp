// Tracks drawn for `camruler track --annotated` (track/track_drawing.h).
#include "camruler/track/track_drawing.h"

#include <gtest/gtest.h>

namespace camruler::track {
namespace {

TEST(TrackDrawing, EachTrackKeepsItsColour) {
  EXPECT_EQ(track_color(1), cv::Scalar(107, 231, 197));
  EXPECT_NE(track_color(1), track_color(2));
  cv::Mat frame(120, 160, CV_8UC3, cv::Scalar(0, 0, 0));
  TrackedObject o;
  o.track_id = 1;
  o.box_in_image = cv::Rect2d(20, 30, 60, 50);
  draw_tracks(frame, {o});
  EXPECT_EQ(frame.at<cv::Vec3b>(55, 20), cv::Vec3b(107, 231, 197));
  EXPECT_EQ(frame.at<cv::Vec3b>(55, 50), cv::Vec3b(0, 0, 0));
}

}  // namespace
}  // namespace camruler::track
