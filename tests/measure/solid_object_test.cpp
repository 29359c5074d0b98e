// measure_solid tells a box, a can and a lying roll apart by their silhouettes alone, reports
// their three dimensions, and leaves a flat card (no height) to the footprint measurement.
#include "camruler/measure/solid_object.h"
#include "camruler/solid/cuboid_fit.h"
#include "camruler/solid/cylinder_fit.h"

#include "../solid/oblique_camera.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace camruler::measure {
namespace {

using solid::testing_support::oblique_camera;
using solid::testing_support::silhouette_of;

struct View {
  solid::PosedCamera camera;
  PlaneHomography sheet_from_image;
  cv::Mat bgr = cv::Mat(1200, 1600, CV_8UC3, cv::Scalar(200, 200, 200));
};

View oblique_view(double tilt_deg) {
  View v;
  v.camera = oblique_camera(tilt_deg, 450, {100, 150});
  const cv::Matx33d& r = v.camera.rotation_cam_from_plane;
  const cv::Vec3d& t = v.camera.translation_cam_from_plane;
  // image_from_plane = K [r1 r2 t] (the plane's z = 0).
  const cv::Matx33d image_from_plane =
      v.camera.camera_matrix *
      cv::Matx33d(r(0, 0), r(0, 1), t[0], r(1, 0), r(1, 1), t[1], r(2, 0), r(2, 1), t[2]);
  v.sheet_from_image = PlaneHomography(image_from_plane).inverse();
  return v;
}

std::vector<cv::Point2d> contour_of(const View& v, const std::vector<cv::Point3d>& points) {
  const auto f = silhouette_of(v.camera, points);
  return {f.begin(), f.end()};
}

TEST(MeasureSolid, ABoxGetsItsLengthWidthAndHeight) {
  const View v = oblique_view(35);
  const auto corners = solid::cuboid_corners({{105, 145}, 0.5, 80, 45, 55});
  const auto s = measure_solid(v.bgr, contour_of(v, {corners.begin(), corners.end()}),
                               v.sheet_from_image, v.camera, {});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->shape, SolidShape::kBox);
  EXPECT_NEAR(s->length_mm, 80, 0.5);
  EXPECT_NEAR(s->width_mm, 45, 0.5);
  EXPECT_NEAR(s->height_mm, 55, 0.5);
  EXPECT_EQ(s->footprint_in_sheet.size(), 4u);
}

TEST(MeasureSolid, ACanIsAStandingCylinder) {
  const View v = oblique_view(30);
  const auto s = measure_solid(
      v.bgr, contour_of(v, solid::rim_points(solid::StandingCylinder{{95, 155}, 36, 95}, 180)),
      v.sheet_from_image, v.camera, {});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->shape, SolidShape::kStandingCylinder);
  EXPECT_NEAR(s->diameter_mm, 72, 0.5);
  EXPECT_NEAR(s->height_mm, 95, 0.8);
}

TEST(MeasureSolid, APenIsALyingCylinder) {
  const View v = oblique_view(40);
  const auto s = measure_solid(
      v.bgr, contour_of(v, solid::rim_points(solid::LyingCylinder{{100, 150}, 1.1, 8, 130}, 180)),
      v.sheet_from_image, v.camera, {});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->shape, SolidShape::kLyingCylinder);
  EXPECT_NEAR(s->length_mm, 130, 0.8);
  EXPECT_NEAR(s->diameter_mm, 16, 0.4);
}

TEST(MeasureSolid, AFlatCardIsLeftToTheFootprint) {
  const View v = oblique_view(35);
  const auto corners = solid::cuboid_corners({{100, 150}, 0.3, 85.6, 54, 0});
  EXPECT_FALSE(measure_solid(v.bgr, contour_of(v, {corners.begin(), corners.begin() + 4}),
                             v.sheet_from_image, v.camera, {}));
}

// A printed box: its colours split it across the middle, not at the top face's edge. The split's
// edge must not pull the box off its silhouette, nor make it look worse than a flat shape.
TEST(MeasureSolid, APrintedBoxIsNotMisledByItsColourSplit) {
  View v = oblique_view(35);
  const solid::Cuboid truth{{105, 145}, 0.5, 80, 45, 12};
  const auto corners = solid::cuboid_corners(truth);
  const std::vector<cv::Point2d> contour = contour_of(v, {corners.begin(), corners.end()});
  std::vector<cv::Point> polygon;
  for (const auto& p : contour) polygon.emplace_back(int(std::lround(p.x)), int(std::lround(p.y)));
  cv::fillPoly(v.bgr, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(40, 60, 200));
  const cv::Rect box = cv::boundingRect(polygon);
  cv::Mat lower = v.bgr(cv::Rect(box.x, box.y + box.height / 2, box.width, box.height / 2));
  cv::Mat painted = cv::Mat(lower.size(), lower.type(), cv::Scalar(200, 120, 30));
  cv::Mat inside = cv::Mat::zeros(v.bgr.size(), CV_8U);
  cv::fillPoly(inside, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(255));
  painted.copyTo(lower, inside(cv::Rect(box.x, box.y + box.height / 2, box.width, box.height / 2)));
  const auto s = measure_solid(v.bgr, contour, v.sheet_from_image, v.camera, {});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->shape, SolidShape::kBox);
  EXPECT_NEAR(s->length_mm, 80, 0.5);
  EXPECT_NEAR(s->width_mm, 45, 0.5);
  EXPECT_NEAR(s->height_mm, 12, 0.5);
}

TEST(MeasureSolid, HeightUpperBoundIsAtLeastTheHeight) {
  const View v = oblique_view(35);
  const auto corners = solid::cuboid_corners({{105, 145}, 0.5, 80, 45, 55});
  const auto bound = height_upper_bound(contour_of(v, {corners.begin(), corners.end()}),
                                        v.sheet_from_image, v.camera);
  ASSERT_TRUE(bound);
  EXPECT_GE(*bound, 55);
  EXPECT_LT(*bound, 400);
}

}  // namespace
}  // namespace camruler::measure
