#include "camruler/stereo/ncc_matcher.h"
#include "camruler/synth/stereo_scene.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace camruler {
namespace {

TEST(StereoRig, AnIdealRigProjectsWithDisparityFocalTimesBaselineOverDepth) {
  const synth::StereoRigSpec rig = synth::downward_rig(1200, {10, -20}, 550, 640, 480, 75);
  const synth::PinholeCamera right = rig.right();
  for (const cv::Point3d p :
       {cv::Point3d(0, 0, 0), cv::Point3d(150, -80, 0), cv::Point3d(-60, 40, 200)}) {
    const auto l = rig.left.project(p), r = right.project(p);
    ASSERT_TRUE(l && r);
    const double depth = 1200 - p.z;
    EXPECT_NEAR(l->x - r->x, 550 * 75 / depth, 1e-9);
    EXPECT_NEAR(l->y, r->y, 1e-9);
  }
  // The rig is centred over the point below it.
  EXPECT_NEAR(rig.left.center_in_world().x + 37.5, 10, 1e-9);
  EXPECT_NEAR(right.center_in_world().x - 37.5, 10, 1e-9);
  EXPECT_NEAR(cv::norm(rig.translation_right_from_left()), 75, 1e-12);
}

TEST(StereoRig, ARotatedRightCameraFollowsOpenCvsConvention) {
  synth::StereoRigSpec rig = synth::downward_rig(1000, {0, 0}, 550, 640, 480, 75);
  rig.right_rotation_rad = {0.01, -0.02, 0.005};
  const synth::PinholeCamera right = rig.right();
  const cv::Point3d p(40, 30, 0);
  const cv::Vec3d in_left = rig.left.cam_from_world.rotation * cv::Vec3d(p.x, p.y, p.z) +
                            rig.left.cam_from_world.translation;
  const cv::Vec3d in_right =
      right.cam_from_world.rotation * cv::Vec3d(p.x, p.y, p.z) + right.cam_from_world.translation;
  const cv::Vec3d via =
      rig.rotation_right_from_left() * in_left + rig.translation_right_from_left();
  EXPECT_LT(cv::norm(in_right - via), 1e-9);
  const cv::Matx33d r = rig.rotation_right_from_left();
  EXPECT_LT(cv::norm(r * r.t() - cv::Matx33d::eye()), 1e-12);
}

TEST(StereoScene, RenderedPairGivesTheTrueDistanceOfAFlatObject) {
  const double height = 1000;
  const synth::StereoRigSpec rig = synth::downward_rig(height, {0, 0}, 550, 640, 480, 75);
  synth::SceneSpec spec;
  synth::FlatObject card;
  card.kind = "rectangle";
  card.outline_in_world = {{-60, -40}, {60, -40}, {60, 40}, {-60, 40}};
  spec.flat_objects.push_back(card);
  const synth::RenderedStereo views = synth::render_stereo(spec, rig);
  ASSERT_EQ(views.left.size(), cv::Size(640, 480));
  cv::Mat lg, rg;
  cv::cvtColor(views.left, lg, cv::COLOR_BGR2GRAY);
  cv::cvtColor(views.right, rg, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point2f> corners;
  for (const auto& c : card.outline_in_world) {
    const auto q = rig.left.project({c.x, c.y, card.thickness_mm});
    corners.emplace_back(float(q->x), float(q->y));
  }
  stereo::MatchOptions options;
  options.margin_fraction = 0.15;
  const stereo::StereoMatch m = stereo::match_in_right(lg, rg, cv::boundingRect(corners), options);
  ASSERT_TRUE(m.matched) << m.reason;
  const double truth = 550 * 75 / (height - card.thickness_mm);
  EXPECT_NEAR(m.disparity_px, truth, 0.25);  // 0.6%: an untextured card on cloth
}

}  // namespace
}  // namespace camruler
