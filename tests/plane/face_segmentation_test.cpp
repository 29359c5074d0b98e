#include "camruler/plane/face_segmentation.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace camruler::plane {
namespace {

// A box seen from the front: the top face in rows [20, 120), the one visible side in rows
// [120, 160), columns [20, 180); "up" is towards row 0. `side_factor` darkens the side;
// `gradient` makes the whole object one face whose shade changes smoothly from top to bottom.
struct FrontBox {
  cv::Mat bgr, mask;
  FrontBox(double side_factor, double gradient) {
    bgr = cv::Mat(180, 200, CV_8UC3, cv::Scalar(200, 200, 200));
    mask = cv::Mat::zeros(bgr.size(), CV_8U);
    const cv::Vec3d top(70, 150, 90);
    for (int y = 20; y < 160; ++y)
      for (int x = 20; x < 180; ++x) {
        double f = y < 120 ? 1.0 : side_factor;
        f *= 1.0 - gradient * (y - 20) / 140.0;
        bgr.at<cv::Vec3b>(y, x) =
            cv::Vec3b(cv::saturate_cast<uchar>(top[0] * f), cv::saturate_cast<uchar>(top[1] * f),
                      cv::saturate_cast<uchar>(top[2] * f));
        mask.at<uint8_t>(y, x) = 255;
      }
    cv::Mat noise(bgr.size(), CV_16SC3);
    cv::RNG rng(3);
    rng.fill(noise, cv::RNG::NORMAL, 0, 2.0);
    cv::Mat wide;
    bgr.convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(bgr, CV_8UC3);
  }
};

// A side only a few Lab units darker than the top (under 7, the merge distance) still is a side:
// a sharp step separates the two.
TEST(SegmentFaces, ASideSlightlyDarkerThanTheTopIsFound) {
  const FrontBox box(0.92, 0.0);
  const FaceSegmentation faces = segment_faces(box.bgr, box.mask, {0, 0}, {0, -1}, {});
  ASSERT_TRUE(faces.has_visible_side) << faces.note;
  const cv::Mat top_truth = cv::Mat::zeros(box.mask.size(), CV_8U);
  top_truth(cv::Rect(20, 20, 160, 100)).setTo(255);
  const double overlap = cv::countNonZero(faces.top_mask & top_truth);
  const double joint = cv::countNonZero(faces.top_mask | top_truth);
  EXPECT_GT(overlap / joint, 0.95);
  ASSERT_GE(faces.upper_edge.size(), 100u);
  for (const cv::Point2d& p : faces.upper_edge) EXPECT_NEAR(p.y, 119.5, 3.0);
}

// The same box with the step rule off (every pair closer than merge_distance merges, as before):
// the side is lost, so the test above depends on the rule.
TEST(SegmentFaces, WithoutTheStepRuleTheSlightlyDarkerSideMerges) {
  const FrontBox box(0.92, 0.0);
  FaceSegmentationOptions options;
  options.step_min_distance = options.merge_distance;
  const FaceSegmentation faces = segment_faces(box.bgr, box.mask, {0, 0}, {0, -1}, options);
  EXPECT_FALSE(faces.has_visible_side);
}

// One face whose shade changes smoothly by as much: k-means splits it, but no step separates the
// parts, so they stay one face (no side).
TEST(SegmentFaces, AShadingGradientIsNotASide) {
  const FrontBox box(1.0, 0.16);
  const FaceSegmentation faces = segment_faces(box.bgr, box.mask, {0, 0}, {0, -1}, {});
  EXPECT_FALSE(faces.has_visible_side);
}

}  // namespace
}  // namespace camruler::plane
