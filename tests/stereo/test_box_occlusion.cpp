#include "camruler/stereo/box_occlusion.h"
#include "camruler/stereo/ncc_matcher.h"
#include "camruler/stereo/visible_surface.h"
#include "stereo_test_images.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace camruler::stereo {
namespace {

using test_images::shifted;
cv::Mat texture(cv::Size size, uint64_t seed) {
  return test_images::texture(size, seed);
}

// A generated pair: a background at disparity 5, a far object (disparity 15) and a nearer one
// (disparity 40) in front of its right part, each a fronto-parallel textured rectangle.
struct TwoObjects {
  cv::Mat left, right;
  cv::Rect far_rect{200, 150, 160, 120}, near_rect{270, 180, 160, 150};
};

TwoObjects two_overlapping_objects() {
  TwoObjects s;
  const cv::Mat background = texture({640, 480}, 31), far = texture({640, 480}, 32),
                near = texture({640, 480}, 33);
  s.left = background.clone();
  s.right = shifted(background, 5);
  auto paint = [&](const cv::Mat& object, const cv::Rect& rect, double d) {
    object(rect).copyTo(s.left(rect));
    const cv::Mat moved = shifted(object, d);
    const cv::Rect in_right = rect - cv::Point(int(d), 0);
    moved(in_right).copyTo(s.right(in_right));
  };
  paint(far, s.far_rect, 15);
  paint(near, s.near_rect, 40);  // drawn last: it hides the far object's lower right
  return s;
}

MatchOptions patches() {
  MatchOptions o;
  o.method = MatchMethod::kPatches;
  return o;
}

TEST(BoxOcclusion, TheFartherBoxIsMeasuredOnWhatShowsOfIt) {
  const TwoObjects s = two_overlapping_objects();
  const std::vector<cv::Rect2d> boxes = {s.far_rect, s.near_rect};
  // On its own, the far box is mostly the near object's pixels: it measures the occluder.
  const StereoMatch alone = match_in_right(s.left, s.right, boxes[0], patches());
  ASSERT_TRUE(alone.matched) << alone.reason;
  EXPECT_NEAR(alone.disparity_px, 40, 0.5);
  const std::vector<StereoMatch> m = match_boxes_in_right(s.left, s.right, boxes, patches());
  ASSERT_EQ(m.size(), 2u);
  ASSERT_TRUE(m[0].matched) << m[0].reason;
  ASSERT_TRUE(m[1].matched) << m[1].reason;
  // Within half a pixel: next to the near object, some of the far one's patches are hidden in
  // the right image only (half-occlusion) and the upper quantile leans slightly on them.
  EXPECT_NEAR(m[0].disparity_px, 15, 0.5);
  EXPECT_NEAR(m[1].disparity_px, 40, 0.2);
}

TEST(BoxOcclusion, OwnDisparityDecidesTheOrderBeforeTheBottomEdge) {
  const std::vector<cv::Rect2d> boxes = {{0, 0, 100, 100}, {50, 20, 100, 50}, {300, 0, 10, 10}};
  // Bottom edges alone: box 0 (bottom 100) is in front of box 1 (bottom 70); box 2 is apart.
  const BoxDepthOrder by_edge = order_boxes_by_depth(boxes, {});
  EXPECT_EQ(by_edge.in_front_of[1], std::vector<size_t>{0});
  EXPECT_TRUE(by_edge.in_front_of[0].empty());
  EXPECT_TRUE(by_edge.in_front_of[2].empty());
  EXPECT_EQ(by_edge.cue[1][0], DepthOrderCue::kBottomEdge);
  // Box 1's own disparity is clearly larger: it is the nearer one.
  const BoxDepthOrder by_disparity = order_boxes_by_depth(boxes, {10.0, 30.0, 5.0});
  EXPECT_EQ(by_disparity.in_front_of[0], std::vector<size_t>{1});
  EXPECT_TRUE(by_disparity.in_front_of[1].empty());
  EXPECT_EQ(by_disparity.cue[0][0], DepthOrderCue::kDisparity);
  // Within the margin (10%), the bottom edge decides again.
  const BoxDepthOrder close = order_boxes_by_depth(boxes, {30.0, 31.0, 5.0});
  EXPECT_EQ(close.in_front_of[1], std::vector<size_t>{0});
}

TEST(BoxOcclusion, HiddenPartsAreLeftOutOfThePatches) {
  const TwoObjects s = two_overlapping_objects();
  const cv::Rect2d hidden(s.near_rect);
  const StereoMatch m = match_in_right(s.left, s.right, s.far_rect, patches(), {hidden});
  ASSERT_TRUE(m.matched) << m.reason;
  EXPECT_NEAR(m.disparity_px, 15, 0.5);
  // Everything hidden: nothing left to match, reported as unmatched.
  const StereoMatch none =
      match_in_right(s.left, s.right, s.far_rect, patches(), {cv::Rect2d(s.far_rect)});
  EXPECT_FALSE(none.matched);
  EXPECT_FALSE(none.reason.empty());
}

TEST(PatchMatching, AnObjectCutOffByTheLeftEdgeIsMeasuredOnWhatShowsInTheRightImage) {
  const cv::Mat left = texture({640, 480}, 34);
  const cv::Mat right = shifted(left, 30);
  // The box starts at x = 0: its first 30 px are outside the right image, the rest is not.
  const StereoMatch m = match_in_right(left, right, cv::Rect2d(0, 200, 150, 90), patches());
  ASSERT_TRUE(m.matched) << m.reason;
  EXPECT_NEAR(m.disparity_px, 30, 0.1);
  // The whole-box match cannot: the template leaves the right image.
  EXPECT_FALSE(match_in_right(left, right, cv::Rect2d(0, 200, 150, 90)).matched);
}

// A vertical plane of constant height seen at an angle, over a background at disparity 5: its
// disparity is d = a u + c, from 20 px at u = 200 to 60 at u = 440, and like any object of
// constant height its image height is proportional to d (rows cy - d/1.5 to cy + d, so 100 px
// at the near end, which spans the box, and 33 at the far end).
struct SlantedObject {
  cv::Mat left, right;
  double a = 40.0 / 240, c = 20 - 40.0 / 240 * 200;
  double cy = 190;
  cv::Rect2d box{200, 150, 240, 100};
  bool covers(double u, double v) const {
    const double d = a * u + c;
    return u >= box.x && u < box.x + box.width && v >= cy - d / 1.5 && v < cy + d;
  }
};

SlantedObject slanted_object() {
  SlantedObject s;
  const cv::Mat object = texture({640, 480}, 35), background = texture({640, 480}, 36);
  s.left = background.clone();
  s.right = shifted(background, 5);
  for (int y = 0; y < s.left.rows; ++y)
    for (int x = 0; x < s.left.cols; ++x) {
      if (s.covers(x, y)) s.left.at<uchar>(y, x) = object.at<uchar>(y, x);
      // right(x') shows left's column x with x' = x - (a x + c).
      const double u = (x + s.c) / (1 - s.a);
      if (s.covers(u, y)) {
        cv::Mat px;
        cv::getRectSubPix(object, {1, 1}, cv::Point2f(float(u), float(y)), px);
        s.right.at<uchar>(y, x) = px.at<uchar>(0, 0);
      }
    }
  return s;
}

TEST(PatchMatching, ASlantedObjectIsMeasuredAtTheMedianDisparityOfItsPixels) {
  const SlantedObject s = slanted_object();
  // The median of d over the object's pixels: each column counts with its height, so with
  // t = u - 200 it solves 20 t + t^2 / 12 = half of the 240 columns' 40 px mean, 4800.
  const double t = (-240 + std::sqrt(240.0 * 240 + 4 * 12 * 4800.0)) / 2;
  const double truth = 20 + t / 6;  // 44.7 px; the box's centre column has 40
  const StereoMatch m = match_in_right(s.left, s.right, s.box, patches());
  ASSERT_TRUE(m.matched) << m.reason;
  EXPECT_NEAR(m.disparity_px, truth, 0.5);
  // Without the slanted fit the mode's cluster takes one stretch of the surface.
  MatchOptions flat = patches();
  flat.slanted_surfaces = false;
  const StereoMatch cluster = match_in_right(s.left, s.right, s.box, flat);
  ASSERT_TRUE(cluster.matched);
  EXPECT_GT(std::abs(cluster.disparity_px - truth), 2.0) << cluster.disparity_px;
}

TEST(VisibleSurface, RayEntryDepthIsExactForAnAxisAlignedBox) {
  // 4 m long across the view (yaw 0), 2 m deep, 1.5 m tall, bottom centre 10 m ahead.
  const UprightBox box{{0, 1.5, 10}, 1.5, 2.0, 4.0, 0.0};
  const auto d = ray_entry_depth(box, {0.1, 0.1, 1});
  ASSERT_TRUE(d);
  EXPECT_NEAR(*d, 9.0, 1e-12);                        // the front face at z = 10 - 1
  EXPECT_FALSE(ray_entry_depth(box, {0.5, 0.1, 1}));  // passes beside it
  EXPECT_FALSE(ray_entry_depth(box, {0, -0.2, 1}));   // above it
}

TEST(VisibleSurface, RaysThatHitABoxInFrontFirstDoNotCount) {
  const double f = 700, cx = 320, cy = 240;
  // A far box whose front face is at z = 19, and a near one (front at 9) before its left half.
  const std::vector<UprightBox> boxes = {{{0, 1.5, 20}, 1.5, 2.0, 4.0, 0.0},
                                         {{-1.5, 1.5, 10}, 1.5, 2.0, 2.0, 0.0}};
  // The far box's 2D box: its front face, x in [-2, 2] m and y in [0, 1.5] m at z = 19.
  const cv::Rect2d far_box(cx - 2 * f / 19, cy, 4 * f / 19, 1.5 * f / 19);
  const VisibleSurface s = visible_surface_depth(boxes, 0, far_box, f, f, cx, cy);
  ASSERT_TRUE(s.depth);
  EXPECT_NEAR(*s.depth, 19.0, 1e-9);
  EXPECT_GT(s.rays_occluded, 0);
  EXPECT_LT(s.rays_occluded, s.rays_hit);
  EXPECT_FALSE(s.hidden);
  // Alone, the same rays see it everywhere.
  const VisibleSurface alone = visible_surface_depth({boxes[0]}, 0, far_box, f, f, cx, cy);
  EXPECT_EQ(alone.rays_occluded, 0);
  EXPECT_EQ(alone.rays_hit, s.rays_hit);
}

}  // namespace
}  // namespace camruler::stereo
