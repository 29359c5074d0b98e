// The whole measurement on generated scenes with known ground truth, with tolerances.
#include "camruler/core/camera_from_homography.h"
#include "camruler/measure/footprint_correction.h"
#include "camruler/measure/measure_pipeline.h"
#include "camruler/synth/scene.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace camruler::measure {
namespace {

const ObjectMeasurement* nearest(const MeasureReport& r, const cv::Point2d& center_in_image) {
  const ObjectMeasurement* best = nullptr;
  double d = 1e9;
  for (const auto& o : r.objects)
    if (cv::norm(o.center_in_image - center_in_image) < d)
      d = cv::norm(o.center_in_image - center_in_image), best = &o;
  return d < 30 ? best : nullptr;
}

struct Errors {
  double sum = 0;
  int n = 0, missed = 0;
  double mae() const { return n ? sum / n : 1e9; }
};

Errors measure_scenes(double tilt_min, double tilt_max, uint64_t first_seed, int count,
                      MeasureMethod method) {
  Errors e;
  for (int i = 0; i < count; ++i) {
    synth::RandomSceneOptions o;
    o.min_tilt_deg = tilt_min;
    o.max_tilt_deg = tilt_max;
    const auto s = synth::render_scene(synth::random_scene(o, first_seed + i));
    MeasureOptions mo;
    mo.method = method;
    const MeasureReport r = measure_image(s.bgr, mo);
    EXPECT_TRUE(r.ok()) << r.message;
    for (const auto& t : s.truth.objects) {
      const ObjectMeasurement* m = nearest(r, t.center_in_image);
      if (!m) {
        ++e.missed;
        continue;
      }
      e.sum += std::abs(m->metrics.length_mm - t.metrics.length_mm) +
               std::abs(m->metrics.width_mm - t.metrics.width_mm);
      e.n += 2;
    }
  }
  return e;
}

TEST(MeasurePipeline, FlatObjectsFromAboveWithinHalfAMillimetre) {
  const Errors e = measure_scenes(0, 10, 500, 4, MeasureMethod::kPlane);
  EXPECT_EQ(e.missed, 0);
  EXPECT_LT(e.mae(), 0.5);
}

TEST(MeasurePipeline, PlaneMethodHoldsAtFiftyDegreesWhereBboxFails) {
  const Errors plane = measure_scenes(40, 50, 600, 3, MeasureMethod::kPlane);
  const Errors bbox = measure_scenes(40, 50, 600, 3, MeasureMethod::kBbox);
  EXPECT_LT(plane.mae(), 1.5);
  EXPECT_GT(bbox.mae(), 3 * plane.mae());
}

TEST(MeasurePipeline, BboxMethodIsThePapersFormula) {
  // Axis-aligned sheet and card seen straight down: the paper's per-axis factors are exact
  // enough, and its diagonal is Eq. 1 of the box.
  synth::SceneSpec spec;
  spec.camera = synth::look_at({105, 148.5, 480}, {105, 148.5, 0}, 0, 1500, 1600, 1200);
  synth::SheetPlacement sheet;
  spec.sheets.push_back(sheet);
  synth::FlatObject card;
  card.kind = "rectangle";
  card.outline_in_world = {{60, 100}, {145.6, 100}, {145.6, 153.98}, {60, 153.98}};
  spec.flat_objects.push_back(card);
  const auto s = synth::render_scene(spec);
  MeasureOptions mo;
  mo.method = MeasureMethod::kBbox;
  const MeasureReport r = measure_image(s.bgr, mo);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.objects.size(), 1u);
  const auto& m = r.objects[0].metrics;
  EXPECT_NEAR(m.length_mm, 85.6, 0.6);
  EXPECT_NEAR(m.width_mm, 53.98, 0.6);
  EXPECT_DOUBLE_EQ(m.diagonal_mm,
                   std::sqrt(m.extent_x_mm * m.extent_x_mm + m.extent_y_mm * m.extent_y_mm));
}

TEST(MeasurePipeline, BoxIsFlaggedAndHeightCorrectionRecoversItsFootprint) {
  synth::SceneSpec spec;
  spec.camera = synth::look_at({60, 40, 300}, {105, 148.5, 0}, 0.1, 1000, 1600, 1200);
  synth::SheetPlacement sheet;
  spec.sheets.push_back(sheet);
  synth::BoxObject box;
  box.center_in_world = {105, 160};
  box.length_mm = 60;
  box.width_mm = 40;
  box.height_mm = 40;
  box.yaw_rad = 0.3;
  spec.boxes.push_back(box);
  const auto s = synth::render_scene(spec);
  MeasureOptions mo;
  mo.measure_solids = false;
  const MeasureReport plain = measure_image(s.bgr, mo);
  ASSERT_TRUE(plain.ok()) << plain.message;
  ASSERT_EQ(plain.objects.size(), 1u);
  EXPECT_TRUE(plain.objects[0].has_height);
  EXPECT_FALSE(plain.objects[0].solid);
  EXPECT_GT(plain.objects[0].metrics.length_mm, 64.0);  // the silhouette is too long
  // Measured in 3D from the silhouette alone: the box's own length, width and height.
  mo.measure_solids = true;
  const MeasureReport solid = measure_image(s.bgr, mo);
  ASSERT_EQ(solid.objects.size(), 1u);
  ASSERT_TRUE(solid.objects[0].solid);
  EXPECT_EQ(solid.objects[0].solid->shape, SolidShape::kBox);
  EXPECT_TRUE(solid.objects[0].height_measured);
  EXPECT_NEAR(solid.objects[0].metrics.length_mm, 60.0, 1.0);
  EXPECT_NEAR(solid.objects[0].metrics.width_mm, 40.0, 1.0);
  EXPECT_NEAR(solid.objects[0].solid->height_mm, 40.0, 1.5);
  mo.object_height_mm = 40;
  const MeasureReport corrected = measure_image(s.bgr, mo);
  ASSERT_EQ(corrected.objects.size(), 1u);
  EXPECT_TRUE(corrected.objects[0].height_corrected);
  EXPECT_FALSE(corrected.objects[0].solid);  // the given height wins
  EXPECT_NEAR(corrected.objects[0].metrics.length_mm, 60.0, 2.0);
  EXPECT_NEAR(corrected.objects[0].metrics.width_mm, 40.0, 2.0);
}

TEST(FootprintCorrection, ExactForAPrismWithKnownPose) {
  const cv::Matx33d K(1400, 0, 800, 0, 1400, 600, 0, 0, 1);
  cv::Matx33d R;
  cv::Rodrigues(cv::Matx31d(0.5, 0.0, 0.0), R);
  const cv::Vec3d t(-100, -100, 400);
  auto project = [&](double x, double y, double z_up) {
    const cv::Vec3d p = K * (R * cv::Vec3d(x, y, -z_up) + t);
    return cv::Point2d(p[0] / p[2], p[1] / p[2]);
  };
  const double h = 30;
  // Silhouette of a 50 x 30 x 30 box at (80..130, 90..120): convex hull of base and top.
  std::vector<cv::Point2f> corners;
  for (double z : {0.0, h})
    for (auto [x, y] : {std::pair{80.0, 90.0}, {130.0, 90.0}, {130.0, 120.0}, {80.0, 120.0}})
      corners.push_back(cv::Point2f(project(x, y, z)));
  std::vector<cv::Point2f> hull;
  cv::convexHull(corners, hull);
  std::vector<cv::Point2d> silhouette(hull.begin(), hull.end());
  const cv::Matx33d image_from_sheet =
      K * cv::Matx33d(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]);
  const PlaneHomography sheet_from_image = PlaneHomography(image_from_sheet).inverse();
  auto pose = pose_from_homography(image_from_sheet, K);
  ASSERT_TRUE(pose);
  const auto outline = correct_footprint(silhouette, sheet_from_image, *pose, K, h);
  const ShapeMetrics m = compute_shape_metrics(outline);
  EXPECT_NEAR(m.length_mm, 50.0, 0.15);
  EXPECT_NEAR(m.width_mm, 30.0, 0.15);
  const ShapeMetrics raw = compute_shape_metrics(sheet_from_image.map(silhouette));
  EXPECT_GT(raw.length_mm + raw.width_mm, 85.0);
}

}  // namespace
}  // namespace camruler::measure
