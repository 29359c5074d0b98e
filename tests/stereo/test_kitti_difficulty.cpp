#include "camruler/stereo/kitti_difficulty.h"

#include <gtest/gtest.h>

namespace camruler::stereo {
namespace {

TEST(KittiDifficulty, LevelsFollowTheDevkitsLimits) {
  EXPECT_EQ(kitti_difficulty(40, 0, 0.15), KittiDifficulty::kEasy);
  EXPECT_EQ(kitti_difficulty(39.9, 0, 0), KittiDifficulty::kModerate);  // too small for easy
  EXPECT_EQ(kitti_difficulty(100, 0, 0.16), KittiDifficulty::kModerate);
  EXPECT_EQ(kitti_difficulty(100, 1, 0.30), KittiDifficulty::kModerate);
  EXPECT_EQ(kitti_difficulty(100, 2, 0), KittiDifficulty::kHard);
  EXPECT_EQ(kitti_difficulty(25, 1, 0.31), KittiDifficulty::kHard);
  EXPECT_EQ(kitti_difficulty(25, 2, 0.50), KittiDifficulty::kHard);
  // Not evaluated by KITTI: truncated over half, under 25 px high, occlusion 3 (unknown).
  EXPECT_FALSE(kitti_difficulty(300, 0, 0.74));
  EXPECT_FALSE(kitti_difficulty(24.9, 0, 0));
  EXPECT_FALSE(kitti_difficulty(100, 3, 0));
}

TEST(KittiDifficulty, LevelsAreCumulative) {
  EXPECT_TRUE(in_kitti_difficulty(50, 0, 0, KittiDifficulty::kEasy));
  EXPECT_TRUE(in_kitti_difficulty(50, 0, 0, KittiDifficulty::kModerate));
  EXPECT_TRUE(in_kitti_difficulty(50, 0, 0, KittiDifficulty::kHard));
  EXPECT_FALSE(in_kitti_difficulty(50, 1, 0, KittiDifficulty::kEasy));
  EXPECT_TRUE(in_kitti_difficulty(50, 1, 0, KittiDifficulty::kHard));
  EXPECT_FALSE(in_kitti_difficulty(50, 2, 0, KittiDifficulty::kModerate));
  EXPECT_STREQ(kitti_difficulty_name(KittiDifficulty::kModerate), "moderate");
}

}  // namespace
}  // namespace camruler::stereo
