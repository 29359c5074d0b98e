// stereo collect's measurement: the largest candidate box is the reference object, and frames are
// averaged per known distance in equal groups, unmatched frames left out.
#include "camruler/stereo/reference_collection.h"
#include "stereo_test_images.h"

#include <gtest/gtest.h>

namespace camruler::stereo {
namespace {

ReferenceFrame frame(double disparity, double paper, double w, double h, double score) {
  ReferenceFrame f;
  f.matched = true;
  f.disparity_px = disparity;
  f.disparity_paper_px = paper;
  f.box_width_px = w;
  f.box_height_px = h;
  f.match_score = score;
  return f;
}

TEST(ReferenceCollection, FramesAreAveragedPerDistanceWithoutTheUnmatched) {
  ReferenceFrame failed;
  failed.reason = "no reference object box";
  const std::vector<ReferenceFrame> frames = {
      frame(20, 20, 100, 80, 0.9), frame(22, 21, 102, 82, 0.7), failed, frame(10, 10, 50, 40, 0.8)};
  const auto records = average_reference_frames(frames, {1000, 2000}, 200, 150, {});
  ASSERT_TRUE(records);
  ASSERT_EQ(records->size(), 2u);
  const ReferenceRecord& near = (*records)[0];
  EXPECT_EQ(near.sample.distance_mm, 1000);
  EXPECT_DOUBLE_EQ(near.sample.disparity_px, 21);
  EXPECT_DOUBLE_EQ(near.sample.box_width_px, 101);
  EXPECT_DOUBLE_EQ(near.sample.box_height_px, 81);
  EXPECT_DOUBLE_EQ(near.disparity_paper_px, 20.5);
  EXPECT_DOUBLE_EQ(near.match_score, 0.8);
  EXPECT_EQ(near.sample.object_width_mm, 200);
  EXPECT_DOUBLE_EQ((*records)[1].sample.disparity_px, 10);  // the failed frame left out
  const auto paper =
      average_reference_frames(frames, {1000, 2000}, 200, 150, DisparityKind::kPaper);
  EXPECT_DOUBLE_EQ((*paper)[0].sample.disparity_px, 20.5);
}

TEST(ReferenceCollection, FramesThatDoNotSplitIntoEqualGroupsAreRefused) {
  EXPECT_FALSE(average_reference_frames({frame(1, 1, 1, 1, 1)}, {1000, 2000}, 200, 150, {}));
  EXPECT_FALSE(average_reference_frames({}, {1000}, 200, 150, {}));
  ReferenceFrame failed;
  const auto records =
      average_reference_frames({failed, frame(5, 5, 9, 9, 1)}, {1000, 2000}, 1, 1, {});
  ASSERT_TRUE(records);
  ASSERT_EQ(records->size(), 1u);  // the first distance had no matched frame
  EXPECT_EQ((*records)[0].sample.distance_mm, 2000);
}

TEST(ReferenceCollection, TheLargestCandidateIsMatched) {
  const cv::Mat left = test_images::texture({320, 240}, 9);
  const cv::Mat right = test_images::shifted(left, 8);
  const ReferenceFrame f =
      measure_reference_frame(left, right, {{200, 60, 30, 30}, {100, 80, 90, 70}}, {});
  ASSERT_TRUE(f.matched) << f.reason;
  EXPECT_EQ(f.box_width_px, 90);
  EXPECT_NEAR(f.disparity_px, 8, 0.1);
  EXPECT_FALSE(measure_reference_frame(left, right, {}, {}).matched);
}

}  // namespace
}  // namespace camruler::stereo
