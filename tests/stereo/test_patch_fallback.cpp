// Objects the patch grid used to drop: faint texture, tall narrow boxes, flat objects in sensor
// noise (the whole box takes over), and boxes hidden by nearer ones (a reason, no result).
#include "camruler/stereo/ncc_matcher.h"
#include "stereo_test_images.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace camruler::stereo {
namespace {

using test_images::shifted;
using test_images::texture;

// An object at disparity d_object pasted over a background at d_background, in both views.
struct Pair {
  cv::Mat left, right;
};
Pair object_on_background(const cv::Mat& background, const cv::Mat& object, cv::Rect where,
                          double d_background, double d_object) {
  Pair p{background.clone(), shifted(background, d_background)};
  object(where).copyTo(p.left(where));
  const cv::Mat object_right = shifted(object, d_object);
  const cv::Rect at_right = where - cv::Point(int(d_object), 0);
  object_right(at_right).copyTo(p.right(at_right));
  return p;
}

MatchOptions patches() {
  MatchOptions o;
  o.method = MatchMethod::kPatches;
  return o;
}

// The patches themselves (not the whole-box fallback) find the object's disparity.
void expect_patches_find(const Pair& p, cv::Rect where, double disparity, int min_patches) {
  const StereoMatch m = match_in_right(p.left, p.right, cv::Rect2d(where), patches());
  ASSERT_TRUE(m.matched) << m.reason;
  EXPECT_EQ(m.matched_by, "patches");
  EXPECT_GE(m.patches_used, min_patches);
  EXPECT_NEAR(m.disparity_px, disparity, 0.3);
}

TEST(PatchFallback, FaintTextureIsMatchedByThePatches) {
  // The object's texture spans 10 grey levels (patch spread about 2): below what the eye sees,
  // but the same in both views, so it correlates.
  const cv::Rect where(300, 150, 160, 200);
  const Pair p = object_on_background(texture({800, 480}, 1, 20, 235),
                                      texture({800, 480}, 2, 123, 133), where, 10, 47);
  expect_patches_find(p, where, 47, 10);
}

TEST(PatchFallback, ATallNarrowBoxGetsAColumnOfPatches) {
  // 14 px wide, 120 tall (a person far away, a bottle): one patch across, several down.
  const cv::Rect where(400, 100, 14, 120);
  const Pair p = object_on_background(texture({800, 480}, 3, 20, 235),
                                      texture({800, 480}, 4, 20, 235), where, 8, 31);
  expect_patches_find(p, where, 31, 3);
}

TEST(PatchFallback, AFlatObjectInSensorNoiseIsMatchedByItsWholeBox) {
  // A uniform object on a textured background, independent noise of 20 grey levels in each view
  // (a dim scene): no patch inside the object correlates, its outline in the whole box does.
  const cv::Rect where(300, 150, 100, 110);
  const cv::Mat flat(480, 800, CV_8U, cv::Scalar(170));
  Pair p = object_on_background(texture({800, 480}, 5, 40, 110), flat, where, 12, 55);
  cv::RNG rng(6);
  for (cv::Mat* image : {&p.left, &p.right}) {
    cv::Mat noise(image->size(), CV_16S), sum;
    rng.fill(noise, cv::RNG::NORMAL, 0, 20);
    image->convertTo(sum, CV_16S);
    sum += noise;
    sum.convertTo(*image, CV_8U);
  }
  const cv::Rect2d box(where.x - 6, where.y - 6, where.width + 12, where.height + 12);
  MatchOptions no_fallback = patches();
  no_fallback.whole_box_fallback = false;
  const StereoMatch without = match_in_right(p.left, p.right, box, no_fallback);
  ASSERT_FALSE(without.matched);
  EXPECT_NE(without.reason.find("too few patches"), std::string::npos) << without.reason;
  const StereoMatch m = match_in_right(p.left, p.right, box, patches());
  ASSERT_TRUE(m.matched) << m.reason;
  EXPECT_EQ(m.matched_by.rfind("box", 0), 0u) << m.matched_by;
  EXPECT_NEAR(m.disparity_px, 55, 1.0);
}

TEST(PatchFallback, ABoxHiddenByANearerOneGetsAReasonNotTheOccludersDepth) {
  const cv::Mat left = texture({640, 480}, 7, 20, 235);
  const cv::Mat right = shifted(left, 20);
  const cv::Rect2d box(300, 200, 60, 60);
  const StereoMatch m = match_in_right(left, right, box, patches(), {cv::Rect2d(290, 190, 80, 80)});
  EXPECT_FALSE(m.matched);
  EXPECT_NE(m.reason.find("occluded"), std::string::npos) << m.reason;
  EXPECT_TRUE(m.matched_by.empty());
}

}  // namespace
}  // namespace camruler::stereo
