#include "camruler/stereo/ncc_matcher.h"

#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace camruler::stereo {
namespace {

// Smooth random texture (blurred noise), seeded.
cv::Mat texture(cv::Size size, uint64_t seed, double blur = 2.0) {
  cv::RNG rng(seed);
  cv::Mat noise(size, CV_32F);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), blur);
  cv::normalize(noise, noise, 20, 235, cv::NORM_MINMAX);
  cv::Mat out;
  noise.convertTo(out, CV_8U);
  return out;
}

// The right view of a fronto-parallel plane: the left image moved left by `shift` px (bicubic).
cv::Mat shifted(const cv::Mat& left, double shift, double dy = 0) {
  cv::Mat right;
  const cv::Matx23d m(1, 0, -shift, 0, 1, dy);
  cv::warpAffine(left, right, m, left.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  return right;
}

TEST(ParabolicPeak, RecoversTheVertexOfAParabola) {
  // y = -(x - 0.3)^2 sampled at -1, 0, 1
  auto y = [](double x) { return -(x - 0.3) * (x - 0.3); };
  EXPECT_NEAR(parabolic_peak_offset(y(-1), y(0), y(1)), 0.3, 1e-12);
  EXPECT_EQ(parabolic_peak_offset(1, 1, 1), 0.0);  // flat: no refinement
}

class KnownShift : public ::testing::TestWithParam<double> {};

TEST_P(KnownShift, WholeBoxFindsItToATenthOfAPixel) {
  const double shift = GetParam();
  const cv::Mat left = texture({640, 480}, 11);
  const cv::Mat right = shifted(left, shift);
  const cv::Rect2d box(300.4, 200.2, 80, 60);
  const StereoMatch m = match_in_right(left, right, box);
  ASSERT_TRUE(m.matched) << m.reason;
  EXPECT_NEAR(m.disparity_px, shift, 0.1);
  EXPECT_NEAR(m.disparity_paper_px, std::round(shift), 1.0);
  EXPECT_GT(m.score, 0.9);
  EXPECT_NEAR(m.box_in_right.x, box.x - shift, 0.1);
  EXPECT_NEAR(m.row_offset_px, 0, 0.1);
}

TEST_P(KnownShift, PatchesFindItToATenthOfAPixel) {
  const double shift = GetParam();
  const cv::Mat left = texture({640, 480}, 12);
  const cv::Mat right = shifted(left, shift);
  MatchOptions options;
  options.method = MatchMethod::kPatches;
  const StereoMatch m = match_in_right(left, right, cv::Rect2d(320, 150, 120, 90), options);
  ASSERT_TRUE(m.matched) << m.reason;
  EXPECT_NEAR(m.disparity_px, shift, 0.1);
  EXPECT_GE(m.patches_used, 10);
  // One depth: the whole box finds it, and the patches search only around it.
  EXPECT_TRUE(m.patch_range_narrowed);
}

INSTANTIATE_TEST_SUITE_P(Shifts, KnownShift, ::testing::Values(3.0, 10.25, 17.5, 42.8, 120.6));

TEST(NccMatcher, FindsAVerticalOffsetInsideTheBand) {
  const cv::Mat left = texture({640, 480}, 13);
  const cv::Mat right = shifted(left, 20.3, 1.6);
  const StereoMatch m = match_in_right(left, right, cv::Rect2d(300, 200, 60, 60));
  ASSERT_TRUE(m.matched);
  EXPECT_NEAR(m.disparity_px, 20.3, 0.1);
  EXPECT_NEAR(m.row_offset_px, 1.6, 0.15);
}

TEST(NccMatcher, AnUnrelatedRightImageIsUnmatchedNotMeasured) {
  const cv::Mat left = texture({640, 480}, 14, 1.0);
  const cv::Mat right = texture({640, 480}, 15, 1.0);
  const StereoMatch m = match_in_right(left, right, cv::Rect2d(300, 200, 80, 60));
  EXPECT_FALSE(m.matched);
  EXPECT_LT(m.score, 0.5);
  EXPECT_FALSE(m.reason.empty());
  EXPECT_TRUE(std::isnan(m.disparity_px));
}

TEST(NccMatcher, AnObjectLeavingTheRightImageIsUnmatched) {
  const cv::Mat left = texture({640, 480}, 16);
  const cv::Mat right = shifted(left, 30);
  // At x = 10 the object would sit at x = -20 in the right image.
  const StereoMatch m = match_in_right(left, right, cv::Rect2d(10, 200, 60, 60));
  EXPECT_FALSE(m.matched);
  EXPECT_NE(m.reason.find("leave"), std::string::npos) << m.reason;
  // Touching the right image's edge while the box is well inside the left one.
  const StereoMatch edge = match_in_right(left, right, cv::Rect2d(25, 200, 60, 60));
  EXPECT_FALSE(edge.matched);
  EXPECT_NE(edge.reason.find("leave"), std::string::npos) << edge.reason;
}

TEST(NccMatcher, ZeroDisparityIsUnmatched) {
  const cv::Mat left = texture({640, 480}, 17);
  const StereoMatch m = match_in_right(left, left.clone(), cv::Rect2d(300, 200, 60, 60));
  EXPECT_FALSE(m.matched);
  EXPECT_NE(m.reason.find("disparity"), std::string::npos) << m.reason;
}

TEST(NccMatcher, BoxesOutsideOrFlatAreUnmatched) {
  const cv::Mat left = texture({640, 480}, 18);
  EXPECT_FALSE(match_in_right(left, left, cv::Rect2d(700, 200, 60, 60)).matched);
  EXPECT_FALSE(match_in_right(left, left, cv::Rect2d(100, 100, 2, 2)).matched);
  const cv::Mat flat(480, 640, CV_8U, cv::Scalar(128));
  const StereoMatch m = match_in_right(flat, flat, cv::Rect2d(300, 200, 60, 60));
  EXPECT_FALSE(m.matched);
}

TEST(NccMatcher, PatchesIgnoreTheBackgroundAroundAnObject) {
  // An object (disparity 40) in front of a background (disparity 10), the box 30% background:
  // the whole-box match is pulled towards the background, the patches' mode is not.
  const cv::Mat background = texture({640, 480}, 19);
  const cv::Mat object = texture({640, 480}, 20);
  const cv::Rect object_rect(300, 150, 100, 150);
  cv::Mat left = background.clone(), right = shifted(background, 10);
  object(object_rect).copyTo(left(object_rect));
  const cv::Mat object_right = shifted(object, 40);
  object_right(object_rect - cv::Point(40, 0)).copyTo(right(object_rect - cv::Point(40, 0)));
  const cv::Rect2d box(270, 120, 160, 210);  // larger than the object
  MatchOptions options;
  options.method = MatchMethod::kPatches;
  const StereoMatch patches = match_in_right(left, right, box, options);
  ASSERT_TRUE(patches.matched) << patches.reason;
  EXPECT_NEAR(patches.disparity_px, 40, 0.2);
  // The whole box does not find the object's disparity here (it is pulled off or falls below
  // the gate), so the patches cannot keep to a range around it: they search the whole row.
  const StereoMatch whole = match_in_right(left, right, box);
  EXPECT_FALSE(whole.matched && std::abs(whole.disparity_px - 40) < 1) << whole.disparity_px;
  EXPECT_FALSE(patches.patch_range_narrowed);
  options.patch_range_from_box = false;
  const StereoMatch everywhere = match_in_right(left, right, box, options);
  ASSERT_TRUE(everywhere.matched);
  EXPECT_DOUBLE_EQ(everywhere.disparity_px, patches.disparity_px);
}

TEST(NccMatcher, CoarseToFinePatchesFindWhatTheFullResolutionSearchFinds) {
  // Large patches (40 x 30 px on a 240 x 180 box) are located on a half-resolution level over
  // the whole row, then refined at full resolution: the same disparity as searching every
  // full-resolution position, on a box whose patches see three different depths.
  const cv::Mat far = texture({900, 400}, 21), near = texture({900, 400}, 22);
  cv::Mat left = far.clone(), right = shifted(far, 12.4);
  const cv::Rect near_rect(430, 120, 200, 180);
  near(near_rect).copyTo(left(near_rect));
  const cv::Mat near_right = shifted(near, 87.3);
  near_right(near_rect - cv::Point(87, 0)).copyTo(right(near_rect - cv::Point(87, 0)));
  MatchOptions coarse;
  coarse.method = MatchMethod::kPatches;
  coarse.patch_coarse_above_px = 24;
  MatchOptions full = coarse;
  full.patch_coarse_above_px = 100000;
  const cv::Rect2d box(420, 110, 240, 180);
  const StereoMatch a = match_in_right(left, right, box, coarse);
  const StereoMatch b = match_in_right(left, right, box, full);
  ASSERT_TRUE(a.matched) << a.reason;
  ASSERT_TRUE(b.matched) << b.reason;
  EXPECT_NEAR(a.disparity_px, 87.3, 0.15);
  EXPECT_NEAR(a.disparity_px, b.disparity_px, 0.02);
  EXPECT_EQ(a.patches_used, b.patches_used);
}

TEST(NccMatcher, PatchResultsDoNotDependOnTheThreads) {
  const cv::Mat left = texture({640, 480}, 23);
  const cv::Mat right = shifted(left, 33.7);
  MatchOptions options;
  options.method = MatchMethod::kPatches;
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const StereoMatch one = match_in_right(left, right, cv::Rect2d(300, 150, 150, 120), options);
  cv::setNumThreads(threads);
  const StereoMatch many = match_in_right(left, right, cv::Rect2d(300, 150, 150, 120), options);
  ASSERT_TRUE(one.matched);
  EXPECT_EQ(one.disparity_px, many.disparity_px);
  EXPECT_EQ(one.patches_used, many.patches_used);
  EXPECT_EQ(one.score, many.score);
}

}  // namespace
}  // namespace camruler::stereo
