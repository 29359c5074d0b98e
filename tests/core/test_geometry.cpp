// Exact expectations for the plane geometry under the measurement: homographies, robust lines,
// focal length and pose from a plane.
#include "camruler/core/camera_from_homography.h"
#include "camruler/core/line2d.h"
#include "camruler/core/plane_homography.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <cmath>
#include <random>

namespace camruler {
namespace {

cv::Matx33d rotation(double rx, double ry, double rz) {
  cv::Matx31d r(rx, ry, rz);
  cv::Matx33d R;
  cv::Rodrigues(r, R);
  return R;
}

// image_from_plane for a camera K, R, t looking at the plane z = 0.
cv::Matx33d plane_to_image(const cv::Matx33d& K, const cv::Matx33d& R, const cv::Vec3d& t) {
  return K * cv::Matx33d(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]);
}

}  // namespace

TEST(PlaneHomography, FromFourPointsIsExactAndInvertible) {
  const std::array<cv::Point2d, 4> image{{{100, 120}, {900, 80}, {950, 700}, {60, 650}}};
  const std::array<cv::Point2d, 4> sheet{{{0, 0}, {210, 0}, {210, 297}, {0, 297}}};
  auto H = PlaneHomography::from_points(image, sheet);
  ASSERT_TRUE(H);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR((*H)(image[i]).x, sheet[i].x, 1e-9);
    EXPECT_NEAR((*H)(image[i]).y, sheet[i].y, 1e-9);
    const cv::Point2d back = H->inverse()(sheet[i]);
    EXPECT_NEAR(back.x, image[i].x, 1e-9);
    EXPECT_NEAR(back.y, image[i].y, 1e-9);
  }
}

TEST(PlaneHomography, CollinearPointsAreRefused) {
  const std::array<cv::Point2d, 4> bad{{{0, 0}, {1, 1}, {2, 2}, {3, 3}}};
  const std::array<cv::Point2d, 4> sheet{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  EXPECT_FALSE(PlaneHomography::from_points(bad, sheet));
}

TEST(PlaneHomography, LocalScaleOfASimilarity) {
  // 4 px per mm, rotated 30 degrees: every point has a local scale of 0.25 mm/px.
  const double c = std::cos(0.5236), s = std::sin(0.5236);
  const PlaneHomography sheet_from_image(
      cv::Matx33d(0.25 * c, -0.25 * s, 3, 0.25 * s, 0.25 * c, -7, 0, 0, 1));
  EXPECT_NEAR(sheet_from_image.local_scale({10, 20}), 0.25, 1e-9);
  EXPECT_NEAR(sheet_from_image.local_scale({1000, -300}), 0.25, 1e-9);
}

TEST(Line2d, IntersectionAndParallel) {
  const Line2d a{{0, 0}, {1, 0}}, b{{5, -3}, {0, 1}};
  auto p = intersect(a, b);
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->x, 5.0);
  EXPECT_DOUBLE_EQ(p->y, 0.0);
  EXPECT_FALSE(intersect(a, Line2d{{0, 1}, {1, 0}}));
  EXPECT_DOUBLE_EQ(a.signed_distance({2, 3}), 3.0);
}

TEST(Line2d, RobustFitIgnoresOutliers) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.1);
  std::vector<cv::Point2d> pts;
  for (int i = 0; i < 80; ++i) pts.emplace_back(i, 0.5 * i + 10 + noise(rng));
  for (int i = 0; i < 20; ++i) pts.emplace_back(4 * i, 200 - i);  // an object across the edge
  auto fit = fit_line_robust(pts, 1.0);
  ASSERT_TRUE(fit);
  EXPECT_GE(fit->inlier_count, 78);
  EXPECT_LE(fit->inlier_count, 81);
  EXPECT_NEAR(std::abs(fit->line.direction.y / fit->line.direction.x), 0.5, 0.005);
  EXPECT_NEAR(fit->line.signed_distance({40, 30}), 0.0, 0.1);
  EXPECT_LT(fit->rms, 0.15);
}

TEST(CameraFromHomography, RecoversFocalAndPose) {
  const double f = 1500;
  const cv::Matx33d K(f, 0, 800, 0, f, 600, 0, 0, 1);
  const cv::Matx33d R = rotation(0.6, -0.2, 0.3);  // about 35 degrees of tilt
  const cv::Vec3d t(-80, 40, 520);
  const cv::Matx33d H = plane_to_image(K, R, t);
  auto focal = focal_from_homography(H, {800, 600});
  ASSERT_TRUE(focal);
  EXPECT_NEAR(*focal, f, 1e-6 * f);
  EXPECT_NEAR(axis_scale_ratio(H * cv::Matx33d(1, 0, 0, 0, 2, 0, 0, 0, 1), K), 2.0, 1e-9);
  auto pose = pose_from_homography(H, K);
  ASSERT_TRUE(pose);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(pose->rotation(r, c), R(r, c), 1e-9);
  EXPECT_NEAR(cv::norm(pose->translation - t), 0.0, 1e-6);
}

TEST(CameraFromHomography, FrontoParallelHasNoFocal) {
  const cv::Matx33d K(1200, 0, 640, 0, 1200, 480, 0, 0, 1);
  const cv::Matx33d H = plane_to_image(K, cv::Matx33d::eye(), {0, 0, 400});
  EXPECT_FALSE(focal_from_homography(H, {640, 480}));
}

TEST(CameraFromHomography, RaisedPlaneProjectsLikeThePointAbove) {
  const cv::Matx33d K(1400, 0, 800, 0, 1400, 600, 0, 0, 1);
  const cv::Matx33d R = rotation(0.4, 0.1, 0.0);
  const cv::Vec3d t(-100, -150, 450);
  auto pose = pose_from_homography(plane_to_image(K, R, t), K);
  ASSERT_TRUE(pose);
  const double h = 40;
  const cv::Matx33d raised = image_from_raised_plane(*pose, K, h);
  // The camera is on the side of -r3 (r3 points into the table), so "up" is -z.
  const cv::Vec3d X(50, 70, -h);
  const cv::Vec3d x_cam = R * X + t;
  const cv::Vec3d p = K * x_cam;
  const cv::Vec3d q = raised * cv::Vec3d(50, 70, 1);
  EXPECT_NEAR(p[0] / p[2], q[0] / q[2], 1e-6);
  EXPECT_NEAR(p[1] / p[2], q[1] / q[2], 1e-6);
}

}  // namespace camruler
