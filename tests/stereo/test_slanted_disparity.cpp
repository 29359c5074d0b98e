#include "camruler/stereo/slanted_disparity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace camruler::stereo {
namespace {

double half_pixel(double) {
  return 0.5;
}

TEST(DisparityLine, RecoversTheLineExactlyAndLeavesOutliers) {
  // d = 0.25 u - 10 at twelve columns, two of them (the ground, the background) far off it.
  std::vector<cv::Point2d> at;
  std::vector<double> d;
  for (int i = 0; i < 12; ++i) {
    const double u = 100 + 20 * i;
    at.emplace_back(u, 50 + 3 * i);  // rows vary too: the line depends on the column alone
    d.push_back(0.25 * u - 10);
  }
  d[3] += 7;
  d[8] -= 12;
  const auto line = fit_disparity_line(at, d, &half_pixel);
  ASSERT_TRUE(line);
  EXPECT_NEAR(line->a, 0.25, 1e-12);
  EXPECT_NEAR(line->c, -10, 1e-9);
  EXPECT_EQ(line->inliers, 10);
  ASSERT_EQ(line->inlier.size(), 12u);
  EXPECT_FALSE(line->inlier[3]);
  EXPECT_FALSE(line->inlier[8]);
  EXPECT_TRUE(line->inlier[0]);
}

TEST(DisparityLine, NeedsSixPoints) {
  const std::vector<cv::Point2d> at = {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}};
  EXPECT_FALSE(fit_disparity_line(at, {1, 2, 3, 4, 5}, &half_pixel));
}

TEST(MedianOverSlantedObject, WeighsEachSampleByItsDisparity) {
  // Samples 10, 20, 30, 40 (weights 0.25, 0.5, 0.75, 1; total 2.5): the weighted median is the
  // first sample whose running weight reaches 1.25, which is 30 (0.25 + 0.5 + 0.75 = 1.5); the
  // even median would lie between 20 and 30.
  EXPECT_EQ(median_over_slanted_object({40, 10, 30, 20}), 30);
  // Equal disparities: every weight is 1, the plain median.
  EXPECT_EQ(median_over_slanted_object({12, 12, 12}), 12);
}

}  // namespace
}  // namespace camruler::stereo
