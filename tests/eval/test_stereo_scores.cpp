// The stereo evaluations' scoring: KITTI objects against their labelled box's visible surface,
// renders' face-on rule and rows, and the Middlebury sample-point tallies, on scenes whose answer
// is known exactly.
#include "camruler/eval/stereo_kitti_score.h"
#include "camruler/eval/stereo_middlebury_score.h"
#include "camruler/eval/stereo_render_score.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace camruler::eval {
namespace {

constexpr double kF = 700, kCx = 600, kCy = 180, kBaselineM = 0.5;

// A rectified KITTI-like rig; a 2 m cube straight ahead whose front face is at 10 m.
KittiFrameTruth cube_ahead() {
  KittiFrameTruth t;
  t.id = "000001";
  t.p2 = cv::Matx34d(kF, 0, kCx, 0, 0, kF, kCy, 0, 0, 0, 1, 0);
  t.p3 = t.p2;
  t.p3(0, 3) = -kF * kBaselineM;
  KittiObjectTruth cube;
  cube.type = "Car";
  cube.box_in_camera = {cv::Vec3d(0, 1, 11), 2, 2, 2, 0};  // bottom centre, h, w, l, yaw
  // The front face's image, shrunk a little so that every ray hits the face.
  const double half = kF * 1 / 10 * 0.9;
  cube.box_in_left = {kCx - half, kCy - half, 2 * half, 2 * half};
  t.objects.push_back(cube);
  return t;
}

stereo::StereoMatch matched_at(double disparity) {
  stereo::StereoMatch m;
  m.matched = true;
  m.disparity_px = disparity;
  m.matched_by = "patches";
  m.score = 0.9;
  return m;
}

TEST(StereoKittiScore, AMatchAtTheFrontFacesDisparityIsExact) {
  int without_truth = 0;
  const auto rows =
      score_kitti_frame(cube_ahead(), {matched_at(kF * kBaselineM / 10)}, &without_truth);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(without_truth, 0);
  EXPECT_NEAR(rows[0].truth_m, 10, 1e-9);
  EXPECT_NEAR(rows[0].estimate_m, 10, 1e-9);
  EXPECT_NEAR(rows[0].center_m, 11, 1e-12);
  EXPECT_TRUE(rows[0].matched);
  EXPECT_NE(kitti_summary_text(rows).find("all          1       100.00%"), std::string::npos)
      << kitti_summary_text(rows);
}

TEST(StereoKittiScore, UnmatchedObjectsAreCountedAndObjectsNoRayReachesAreLeftOut) {
  KittiFrameTruth t = cube_ahead();
  KittiObjectTruth elsewhere = t.objects[0];
  elsewhere.box_in_left.x += 400;  // its 2D box shows something else: no ray reaches the cube
  t.objects.push_back(elsewhere);
  stereo::StereoMatch unmatched;
  unmatched.reason = "no match above the score gate";
  int without_truth = 0;
  const auto rows = score_kitti_frame(t, {unmatched, matched_at(35)}, &without_truth);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(without_truth, 1);
  EXPECT_FALSE(rows[0].matched);
  EXPECT_EQ(rows[0].reason, "no match above the score gate");
  const std::string text = kitti_summary_text(rows);
  EXPECT_NE(text.find("unmatched    1"), std::string::npos) << text;
  EXPECT_NE(kitti_per_object_text(rows).find("unmatched: no match"), std::string::npos);
}

TEST(StereoRenderScore, CylindersAlwaysAndBoxesOnlyFaceOnHaveTheirSizeScored) {
  const double deg = CV_PI / 180;
  EXPECT_TRUE(render_size_scored("cylinder_standing", std::cos(60 * deg)));
  EXPECT_TRUE(render_size_scored("box", std::cos((kFaceOnDegrees - 1) * deg)));
  EXPECT_FALSE(render_size_scored("box", std::cos((kFaceOnDegrees + 1) * deg)));
}

TEST(StereoRenderScore, RowsCarryThePinholeEstimateOrTheReason) {
  RenderObjectTruth can;
  can.id = 3;
  can.shape = "cylinder";
  can.box = {100, 100, 55, 110};
  can.z_mm = 1000;
  can.width_mm = 50;
  can.height_mm = 100;
  can.size_scored = true;
  stereo::StereoMatch unmatched;
  unmatched.reason = "no texture";
  const auto model = stereo::DistanceModel::pinhole(1100, 60);
  const auto rows = score_render_scene("0001", {can, can}, {matched_at(66), unmatched}, model);
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_TRUE(rows[0].estimate);
  EXPECT_DOUBLE_EQ(rows[0].estimate->distance_mm, 1000);
  EXPECT_DOUBLE_EQ(rows[0].estimate->width_mm, 50);
  EXPECT_FALSE(rows[1].estimate);
  EXPECT_EQ(rows[1].reason, "no texture");
  const std::string text = render_summary_text(rows);
  EXPECT_NE(text.find("distance     1 objects  100.00%"), std::string::npos) << text;
  EXPECT_NE(text.find("no result    1 of 2"), std::string::npos) << text;
}

TEST(StereoMiddleburyScore, AShiftedTextureIsMatchedAtItsDisparity) {
  cv::Mat noise(200, 300, CV_32F);
  cv::RNG(4).fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.5);
  cv::normalize(noise, noise, 10, 245, cv::NORM_MINMAX);
  cv::Mat left, right;
  noise.convertTo(left, CV_8U);
  cv::warpAffine(left, right, cv::Matx23d(1, 0, -7, 0, 1, 0), left.size(), cv::INTER_CUBIC,
                 cv::BORDER_REFLECT);
  const cv::Mat truth(left.size(), CV_32F, cv::Scalar(7));
  const MiddleburyScore s = score_middlebury_scene(left, right, truth, cv::Mat(), {});
  EXPECT_GT(s.points, 20);
  EXPECT_EQ(s.matched, s.points);
  EXPECT_EQ(s.within_1px, s.matched);
  EXPECT_NE(middlebury_row_text("shifted", s).find("100.0%"), std::string::npos);
}

}  // namespace
}  // namespace camruler::eval
