#include "camruler/plane/background_difference.h"

#include "camruler/plane/locate.h"
#include "exact_calibration.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <vector>

namespace camruler::plane {
namespace {

struct BesideScene {
  synth::WorkplaneSceneSpec spec;
  synth::WorkplaneScene empty, scene;
  PlaneCalibration cal;  // exact: the plane frame is the board frame
};

BesideScene beside_scene(uint64_t seed, bool shadows) {
  synth::RandomWorkplaneOptions o;
  o.beside_board = true;
  o.min_boxes = 2, o.max_boxes = 3;
  o.cast_shadows = shadows;
  BesideScene s;
  s.spec = synth::random_workplane_scene(o, seed);
  s.empty = synth::render_workplane(s.spec, false);
  s.scene = synth::render_workplane(s.spec, true);
  s.cal = calibration_of(s.spec.camera);
  s.cal.board = {s.spec.board_squares_x - 1, s.spec.board_squares_y - 1, s.spec.square_mm};
  s.cal.board_size_mm = {s.spec.board_squares_x * s.spec.square_mm,
                         s.spec.board_squares_y * s.spec.square_mm};
  s.cal.mm_per_px = 0.3;
  return s;
}

// The empty photo under other light: brighter, warmer, and a gradient across the image.
cv::Mat relit(const cv::Mat& bgr) {
  cv::Mat out(bgr.size(), CV_8UC3);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const double g = 1.1 + 0.15 * (double(x) / bgr.cols - 0.5);
      const cv::Vec3b v = bgr.at<cv::Vec3b>(y, x);
      out.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uint8_t>(0.95 * g * v[0] + 3),
                                          cv::saturate_cast<uint8_t>(g * v[1]),
                                          cv::saturate_cast<uint8_t>(1.08 * g * v[2] - 2));
    }
  return out;
}

// Per true box, the distance from its footprint centre to the nearest found cuboid's centre.
std::vector<double> cuboid_errors(const BesideScene& s, const LocateReport& report) {
  std::vector<double> errors;
  for (const auto& truth : s.scene.boxes) {
    double best = 1e9;
    for (const LocatedObject& o : report.objects)
      if (o.cuboid)
        best = std::min(best, cv::norm(o.cuboid->center_in_plane - truth.box.center_in_board));
    errors.push_back(best);
  }
  return errors;
}

// Over several generated cells: nearly every box found (a cuboid within 20 mm), none spurious,
// most within 1.5 mm. The rest are grey boxes whose shaded sides look like the table darkened,
// the case docs/WORKPLANE.md names as this finder's limit.
void expect_boxes_found(const std::vector<uint64_t>& seeds, bool shadows, bool relight,
                        double min_found_share, double min_close_share) {
  int boxes = 0, close = 0, found = 0, objects = 0;
  for (uint64_t seed : seeds) {
    const BesideScene s = beside_scene(seed, shadows);
    const LocateReport report = locate_objects_against_background(
        s.cal, s.scene.bgr, relight ? relit(s.empty.bgr) : s.empty.bgr, {});
    ASSERT_TRUE(report.ok()) << report.reason;
    EXPECT_EQ(report.object_finder, "background-difference");
    objects += int(report.objects.size());
    for (double e : cuboid_errors(s, report)) {
      ++boxes;
      found += e < 20;
      close += e < 1.5;
    }
  }
  std::printf("%d boxes: %d found, %d within 1.5 mm, %d objects\n", boxes, found, close, objects);
  EXPECT_GE(found, min_found_share * boxes);
  EXPECT_LE(objects, boxes) << "spurious objects";
  EXPECT_GE(close, min_close_share * boxes) << close << " of " << boxes << " within 1.5 mm";
}

TEST(BackgroundDifference, BoxesBesideTheBoardAreFoundUnderChangedLight) {
  expect_boxes_found({1, 2, 3, 4, 5, 6}, false, true, 0.9, 0.7);
}

TEST(BackgroundDifference, TheBoardFinderAloneFindsNoneOfThem) {
  const BesideScene s = beside_scene(2, false);
  const LocateReport report = locate_objects(s.cal, s.scene.bgr, {});
  EXPECT_TRUE(report.objects.empty());
}

TEST(BackgroundDifference, CastShadowsOnTheTableAreNotObjects) {
  // Hard light: a grey box's shaded sides in its own shadow's colour are the misses.
  expect_boxes_found({3, 4, 5}, true, false, 0.8, 0.5);
  // Without the shadow model the shadows join the silhouettes and the outlines grow.
  const BesideScene s = beside_scene(3, true);
  const LocateReport report =
      locate_objects_against_background(s.cal, s.scene.bgr, s.empty.bgr, {});
  LocateOptions keep;
  keep.background.remove_shadows = false;
  const LocateReport with_shadows =
      locate_objects_against_background(s.cal, s.scene.bgr, s.empty.bgr, keep);
  double area = 0, area_with = 0;
  for (const auto& o : report.objects) area += cv::contourArea(o.silhouette);
  for (const auto& o : with_shadows.objects) area_with += cv::contourArea(o.silhouette);
  EXPECT_GT(area_with, 1.1 * area);
}

TEST(BackgroundDifference, LightingChangeIsRecovered) {
  cv::Mat empty(300, 400, CV_8UC3);
  cv::randu(empty, cv::Scalar::all(40), cv::Scalar::all(200));
  cv::Mat photo;
  empty.convertTo(photo, CV_8U, 1.2, 5);
  const cv::Mat everywhere(empty.size(), CV_8U, cv::Scalar(255));
  const auto l = estimate_lighting_change(photo, empty, everywhere);
  ASSERT_TRUE(l);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(l->gain_at({200, 150})[c], 1.2, 0.01);
    EXPECT_NEAR(l->offset_at({200, 150})[c], 5, 1.0);
  }
  EXPECT_GT(l->inlier_share, 0.9);
}

TEST(BackgroundDifference, TheSamePhotoAsBackgroundFindsNothingAndSaysSo) {
  const BesideScene s = beside_scene(2, false);
  const LocateReport report =
      locate_objects_against_background(s.cal, s.scene.bgr, s.scene.bgr, {});
  ASSERT_TRUE(report.ok()) << report.reason;
  EXPECT_TRUE(report.objects.empty());
  EXPECT_NE(report.note.find("same as the background"), std::string::npos) << report.note;
}

TEST(BackgroundDifference, ABackgroundOfAnotherSizeIsRefused) {
  const BesideScene s = beside_scene(2, false);
  cv::Mat small;
  cv::resize(s.empty.bgr, small, {}, 0.5, 0.5);
  const LocateReport report = locate_objects_against_background(s.cal, s.scene.bgr, small, {});
  EXPECT_FALSE(report.ok());
  EXPECT_NE(report.reason.find("800x600"), std::string::npos) << report.reason;
}

TEST(BackgroundDifference, AnotherCellOrAMovedCameraIsRefused) {
  const BesideScene s = beside_scene(2, false);
  const BesideScene other = beside_scene(9, false);
  const LocateReport report =
      locate_objects_against_background(s.cal, s.scene.bgr, other.empty.bgr, {});
  EXPECT_FALSE(report.ok());
  EXPECT_NE(report.reason.find("same cell"), std::string::npos) << report.reason;
}

TEST(BackgroundDifference, EmptyOrGreyImagesAreRefusedNotCrashed) {
  const BesideScene s = beside_scene(2, false);
  cv::Mat grey;
  cv::cvtColor(s.empty.bgr, grey, cv::COLOR_BGR2GRAY);
  EXPECT_FALSE(locate_objects_against_background(s.cal, s.scene.bgr, grey, {}).ok());
  EXPECT_FALSE(locate_objects_against_background(s.cal, cv::Mat(), s.empty.bgr, {}).ok());
}

}  // namespace
}  // namespace camruler::plane
