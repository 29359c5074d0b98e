// Camera model of synth/scene.h: projection against OpenCV, look-at geometry, sheet frames.
#include "camruler/synth/scene.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <cmath>
#include <random>

namespace camruler::synth {
namespace {

TEST(PinholeCamera, ProjectMatchesOpenCvProjectPoints) {
  PinholeCamera cam = look_at({40, -30, 520}, {10, 5, 0}, 0.7, 1450, 1600, 1200);
  cam.cx = 812.5;
  cam.cy = 590.25;
  cam.fy = 1452;
  cam.distortion = {-0.18, 0.03, 0.0008, -0.0005, 0.002};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-150, 150);
  std::vector<cv::Point3d> world;
  for (int i = 0; i < 50; ++i) world.emplace_back(u(rng), u(rng), std::abs(u(rng)) / 3);
  cv::Mat rvec;
  cv::Rodrigues(cv::Mat(cam.cam_from_world.rotation), rvec);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(world, rvec, cv::Mat(cam.cam_from_world.translation), cv::Mat(cam.intrinsics()),
                    cv::Mat(cam.distortion), expected);
  for (size_t i = 0; i < world.size(); ++i) {
    const auto p = cam.project(world[i]);
    ASSERT_TRUE(p.has_value());
    EXPECT_NEAR(p->x, expected[i].x, 1e-7);
    EXPECT_NEAR(p->y, expected[i].y, 1e-7);
  }
}

TEST(PinholeCamera, PointBehindCameraHasNoProjection) {
  const PinholeCamera cam = look_at({0, 0, 500}, {0, 0, 0}, 0, 1400, 1600, 1200);
  EXPECT_FALSE(cam.project({0, 0, 600}).has_value());
  EXPECT_TRUE(cam.project({0, 0, 499}).has_value());
}

TEST(LookAt, TiltZeroLooksStraightDownWithWorldXToTheRight) {
  const PinholeCamera cam = look_at({12, -7, 480}, {12, -7, 0}, 0, 1300, 1600, 1200);
  const cv::Matx33d r = cam.cam_from_world.rotation;
  EXPECT_NEAR(cv::determinant(r), 1.0, 1e-12);
  const cv::Matx33d should_be_eye = r * r.t();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(should_be_eye(i, j), i == j ? 1.0 : 0.0, 1e-12);
  EXPECT_NEAR(camera_tilt_deg(cam), 0.0, 1e-9);
  // Optical axis along world -z.
  EXPECT_NEAR(r(2, 0), 0, 1e-12);
  EXPECT_NEAR(r(2, 1), 0, 1e-12);
  EXPECT_NEAR(r(2, 2), -1, 1e-12);
  const cv::Point3d c = cam.center_in_world();
  EXPECT_NEAR(c.x, 12, 1e-9);
  EXPECT_NEAR(c.y, -7, 1e-9);
  EXPECT_NEAR(c.z, 480, 1e-9);
  const auto target = cam.project({12, -7, 0});
  ASSERT_TRUE(target);
  EXPECT_NEAR(target->x, 800, 1e-9);
  EXPECT_NEAR(target->y, 600, 1e-9);
  // 48 mm at 480 mm distance with f = 1300 px: 130 px; world +x right, world +y up.
  const auto right = cam.project({12 + 48, -7, 0});
  const auto up = cam.project({12, -7 + 48, 0});
  EXPECT_NEAR(right->x - 800, 130, 1e-9);
  EXPECT_NEAR(right->y, 600, 1e-9);
  EXPECT_NEAR(up->y - 600, -130, 1e-9);
}

TEST(LookAt, TiltAndRoll) {
  const double tilt = 25 * CV_PI / 180;
  const cv::Point3d eye(500 * std::sin(tilt), 0, 500 * std::cos(tilt));
  const PinholeCamera a = look_at(eye, {0, 0, 0}, 0, 1400, 1600, 1200);
  EXPECT_NEAR(camera_tilt_deg(a), 25, 1e-9);
  const PinholeCamera b = look_at(eye, {0, 0, 0}, CV_PI / 2, 1400, 1600, 1200);
  EXPECT_NEAR(camera_tilt_deg(b), 25, 1e-9);
  // Roll keeps the target at the principal point and rotates the image about it by 90 degrees.
  const auto ta = a.project({0, 0, 0}), tb = b.project({0, 0, 0});
  EXPECT_NEAR(tb->x, 800, 1e-9);
  EXPECT_NEAR(tb->y, 600, 1e-9);
  const auto pa = a.project({0, 30, 0}), pb = b.project({0, 30, 0});
  const cv::Point2d da = *pa - *ta, db = *pb - *tb;
  EXPECT_NEAR(cv::norm(da), cv::norm(db), 1e-9);
  EXPECT_NEAR(da.dot(db), 0, 1e-6);
}

TEST(SheetPlacement, SheetAndWorldFramesAreInverse) {
  SheetPlacement s;
  s.corner_in_world = {-40, 73.5};
  s.yaw_rad = 1.1;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-300, 300);
  for (int i = 0; i < 100; ++i) {
    const cv::Point2d p(u(rng), u(rng));
    const cv::Point2d q = s.world_from_sheet(s.sheet_from_world(p));
    EXPECT_NEAR(q.x, p.x, 1e-9);
    EXPECT_NEAR(q.y, p.y, 1e-9);
  }
  const cv::Point2d corner = s.world_from_sheet({0, 0});
  EXPECT_NEAR(corner.x, -40, 1e-12);
  EXPECT_NEAR(corner.y, 73.5, 1e-12);
  s.yaw_rad = CV_PI / 2;
  const cv::Point2d x_axis = s.world_from_sheet({10, 0}) - s.corner_in_world;
  EXPECT_NEAR(x_axis.x, 0, 1e-12);
  EXPECT_NEAR(x_axis.y, 10, 1e-12);
}

TEST(Lighting, NamesRoundTrip) {
  for (Lighting l : kAllLightings) {
    const auto parsed = parse_lighting(lighting_name(l));
    ASSERT_TRUE(parsed);
    EXPECT_EQ(*parsed, l);
  }
  EXPECT_EQ(parse_lighting("Flash"), Lighting::kFlash);
  EXPECT_FALSE(parse_lighting("sunny").has_value());
}

}  // namespace
}  // namespace camruler::synth
