#include "camruler/track/track_smoother.h"

#include <gtest/gtest.h>

#include <limits>

namespace camruler::track {
namespace {

TEST(TrackValueSmoother, MedianRejectsAnOutlierAndWindowSlides) {
  TrackValueSmoother s({.window = 5});
  EXPECT_EQ(*s.update(1, 1, 10), 10);
  EXPECT_EQ(*s.update(1, 2, 12), 11);    // even count: mean of the two middle values
  EXPECT_EQ(*s.update(1, 3, 500), 12);   // one wild value does not move the median
  EXPECT_EQ(*s.update(1, 4, 11), 11.5);  // {10, 11, 12, 500}
  EXPECT_EQ(*s.update(1, 5, 13), 12);
  EXPECT_EQ(*s.update(1, 6, 14), 13);  // 10 left the window: {12, 500, 11, 13, 14}
  EXPECT_EQ(s.samples(1), 5);
}

TEST(TrackValueSmoother, MeanTracksAreIndependentAndNonFiniteIsIgnored) {
  TrackValueSmoother s({.window = 3, .method = SmootherOptions::Method::kMean});
  s.update(1, 1, 3);
  s.update(2, 1, 100);
  EXPECT_EQ(*s.update(1, 2, 6), 4.5);
  EXPECT_EQ(*s.update(1, 3, std::numeric_limits<double>::quiet_NaN()), 4.5);
  EXPECT_EQ(*s.value(2), 100);
  EXPECT_FALSE(s.value(3));
  EXPECT_FALSE(s.update(4, 1, std::numeric_limits<double>::infinity()));
}

TEST(TrackValueSmoother, ForgetsStaleTracks) {
  TrackValueSmoother s({.forget_after_frames = 10});
  s.update(1, 1, 1);
  s.update(2, 5, 2);
  s.forget_stale(12);  // track 1 unseen for 11 frames
  EXPECT_EQ(s.tracks(), 1u);
  EXPECT_FALSE(s.value(1));
  EXPECT_EQ(*s.value(2), 2);
}

}  // namespace
}  // namespace camruler::track
