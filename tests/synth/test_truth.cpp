// compute_truth and its JSON form.
#include "camruler/io/scene_truth_json.h"
#include "camruler/synth/scene.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <sys/wait.h>
#include <unistd.h>

namespace camruler::synth {
namespace {

SceneSpec scene_with_sheet(double yaw) {
  SceneSpec s;
  s.camera = look_at({20, 10, 600}, {0, 0, 0}, 0.3, 1200, 1600, 1200);
  SheetPlacement sheet;
  sheet.corner_in_world = {-100, -140};
  sheet.yaw_rad = yaw;
  s.sheets.push_back(sheet);
  return s;
}

TEST(ComputeTruth, RectangleMetricsInTheSheetFrame) {
  SceneSpec s = scene_with_sheet(0.4);
  // An 80 x 50 mm rectangle centred at (100, 120) in the sheet frame, its long side at 30 deg.
  const double a = 30 * CV_PI / 180;
  FlatObject card;
  card.kind = "rectangle";
  for (const cv::Point2d& c : {cv::Point2d(-40, -25), {40, -25}, {40, 25}, {-40, 25}}) {
    const cv::Point2d in_sheet(100 + c.x * std::cos(a) - c.y * std::sin(a),
                               120 + c.x * std::sin(a) + c.y * std::cos(a));
    card.outline_in_world.push_back(s.sheets[0].world_from_sheet(in_sheet));
  }
  s.flat_objects.push_back(card);
  const SceneTruth t = compute_truth(s);
  ASSERT_EQ(t.objects.size(), 1u);
  const ObjectTruth& o = t.objects[0];
  EXPECT_EQ(o.kind, "rectangle");
  EXPECT_NEAR(o.metrics.length_mm, 80, 1e-3);
  EXPECT_NEAR(o.metrics.width_mm, 50, 1e-3);
  EXPECT_NEAR(o.metrics.angle_deg, 30, 1e-3);
  EXPECT_NEAR(o.metrics.area_mm2, 4000, 1e-6);
  EXPECT_NEAR(o.center_in_sheet.x, 100, 1e-9);
  EXPECT_NEAR(o.center_in_sheet.y, 120, 1e-9);
  const cv::Point2d w = s.sheets[0].world_from_sheet({100, 120});
  const cv::Point2d expected = *s.camera.project({w.x, w.y, 0});
  EXPECT_NEAR(o.center_in_image.x, expected.x, 1e-9);
  EXPECT_NEAR(o.center_in_image.y, expected.y, 1e-9);
  EXPECT_FALSE(o.overhangs_sheet);
  EXPECT_TRUE(o.fully_visible);
  EXPECT_DOUBLE_EQ(o.height_mm, 0);
}

TEST(ComputeTruth, SheetCornersInOrderAndObjectFlags) {
  SceneSpec s = scene_with_sheet(-0.2);
  FlatObject half_off;  // crosses the sheet's x = 0 edge
  half_off.kind = "rectangle";
  for (const cv::Point2d& c : {cv::Point2d(-20, 100), {20, 100}, {20, 130}, {-20, 130}})
    half_off.outline_in_world.push_back(s.sheets[0].world_from_sheet(c));
  FlatObject far_away;
  far_away.kind = "triangle";
  far_away.outline_in_world = {{2000, 0}, {2050, 0}, {2000, 50}};
  s.flat_objects = {half_off, far_away};
  const SceneTruth t = compute_truth(s);
  const cv::Point2d in_sheet[4] = {{0, 0}, {210, 0}, {210, 297}, {0, 297}};
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d w = s.sheets[0].world_from_sheet(in_sheet[i]);
    const cv::Point2d p = *s.camera.project({w.x, w.y, 0});
    EXPECT_NEAR(t.sheet_corners_in_image[0][i].x, p.x, 1e-9);
    EXPECT_NEAR(t.sheet_corners_in_image[0][i].y, p.y, 1e-9);
  }
  EXPECT_TRUE(t.objects[0].overhangs_sheet);
  EXPECT_TRUE(t.objects[0].fully_visible);
  EXPECT_FALSE(t.objects[1].overhangs_sheet);
  EXPECT_FALSE(t.objects[1].fully_visible);
}

TEST(ComputeTruth, DiscAndBoxMetrics) {
  SceneSpec s = scene_with_sheet(0);
  FlatObject coin;
  coin.kind = "disc";
  for (int i = 0; i < 720; ++i)
    coin.outline_in_world.emplace_back(20 * std::cos(i * CV_PI / 360),
                                       20 * std::sin(i * CV_PI / 360));
  BoxObject box;
  box.center_in_world = {-40, 30};
  box.yaw_rad = 0.5;
  box.length_mm = 70;
  box.width_mm = 45;
  box.height_mm = 33;
  s.flat_objects = {coin};
  s.boxes = {box};
  const SceneTruth t = compute_truth(s);
  ASSERT_EQ(t.objects.size(), 2u);
  EXPECT_NEAR(t.objects[0].metrics.area_mm2, CV_PI * 400, CV_PI * 400 * 1e-4);
  EXPECT_NEAR(t.objects[0].metrics.max_feret_mm, 40, 1e-3);
  EXPECT_EQ(t.objects[1].kind, "box");
  EXPECT_NEAR(t.objects[1].metrics.length_mm, 70, 1e-3);
  EXPECT_NEAR(t.objects[1].metrics.width_mm, 45, 1e-3);
  EXPECT_NEAR(t.objects[1].metrics.angle_deg, 0.5 * 180 / CV_PI, 1e-3);
  EXPECT_DOUBLE_EQ(t.objects[1].height_mm, 33);
  const cv::Point2d c_sheet = s.sheets[0].sheet_from_world({-40, 30});
  EXPECT_NEAR(t.objects[1].center_in_sheet.x, c_sheet.x, 1e-9);
  EXPECT_NEAR(t.objects[1].center_in_sheet.y, c_sheet.y, 1e-9);
  // The box's bounding box in the image holds the projections of its top corners.
  const cv::Rect2d& bbox = t.objects[1].bbox_in_image;
  for (const auto& q : box_footprint_in_world(box))
    for (double z : {0.0, 33.0}) {
      const cv::Point2d p = *s.camera.project({q.x, q.y, z});
      EXPECT_GE(p.x, bbox.x - 1e-9);
      EXPECT_GE(p.y, bbox.y - 1e-9);
      EXPECT_LE(p.x, bbox.x + bbox.width + 1e-9);
      EXPECT_LE(p.y, bbox.y + bbox.height + 1e-9);
    }
  EXPECT_GT(bbox.width, 70 * 1200 / 600.0 * 0.9);
  // The silhouette is the hull of the projected top and bottom: it holds every projected corner
  // and the footprint's centre, and spans the bounding box.
  const std::vector<cv::Point2d>& hull = t.objects[1].silhouette_in_image;
  ASSERT_GE(hull.size(), 4u);
  std::vector<cv::Point2f> hull_f(hull.begin(), hull.end());
  for (const auto& q : box_footprint_in_world(box))
    for (double z : {0.0, 33.0}) {
      const cv::Point2d p = *s.camera.project({q.x, q.y, z});
      EXPECT_GE(cv::pointPolygonTest(hull_f, cv::Point2f(p), true), -0.01);
    }
  EXPECT_GT(cv::pointPolygonTest(hull_f, cv::Point2f(t.objects[1].center_in_image), false), 0);
  EXPECT_NEAR(cv::boundingRect(hull_f).width, bbox.width, 1.01);
}

TEST(SceneTruthJson, RoundTripIsExact) {
  RandomSceneOptions o;
  o.max_boxes = 2;
  o.allow_overhang = true;
  o.allow_distortion = true;
  const SceneTruth t = compute_truth(random_scene(o, 21));
  const std::string text = io::scene_truth_to_json(t).dump(2);
  std::string error;
  const auto back = io::scene_truth_from_json(nlohmann::json::parse(text), &error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(back->lighting, t.lighting);
  EXPECT_EQ(back->tilt_deg, t.tilt_deg);
  EXPECT_EQ(back->image_size, t.image_size);
  EXPECT_EQ(back->intrinsics, t.intrinsics);
  EXPECT_EQ(back->distortion, t.distortion);
  EXPECT_EQ(back->cam_from_world.rotation, t.cam_from_world.rotation);
  EXPECT_EQ(back->cam_from_world.translation, t.cam_from_world.translation);
  ASSERT_EQ(back->sheet_corners_in_image.size(), t.sheet_corners_in_image.size());
  EXPECT_EQ(back->sheet_corners_in_image[0], t.sheet_corners_in_image[0]);
  ASSERT_EQ(back->objects.size(), t.objects.size());
  for (size_t i = 0; i < t.objects.size(); ++i) {
    const ObjectTruth &a = t.objects[i], &b = back->objects[i];
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.metrics.length_mm, b.metrics.length_mm);
    EXPECT_EQ(a.metrics.width_mm, b.metrics.width_mm);
    EXPECT_EQ(a.metrics.angle_deg, b.metrics.angle_deg);
    EXPECT_EQ(a.metrics.diagonal_mm, b.metrics.diagonal_mm);
    EXPECT_EQ(a.metrics.area_mm2, b.metrics.area_mm2);
    EXPECT_EQ(a.metrics.max_feret_mm, b.metrics.max_feret_mm);
    EXPECT_EQ(a.metrics.centroid_mm, b.metrics.centroid_mm);
    EXPECT_EQ(a.height_mm, b.height_mm);
    EXPECT_EQ(a.center_in_image, b.center_in_image);
    EXPECT_EQ(a.center_in_sheet, b.center_in_sheet);
    EXPECT_EQ(a.overhangs_sheet, b.overhangs_sheet);
    EXPECT_EQ(a.fully_visible, b.fully_visible);
    EXPECT_EQ(a.bbox_in_image, b.bbox_in_image);
    EXPECT_EQ(a.silhouette_in_image, b.silhouette_in_image);
  }
  EXPECT_EQ(back->table, t.table);
}

TEST(SceneTruthJson, RejectsOtherDocumentsWithASentence) {
  std::string error;
  EXPECT_FALSE(io::scene_truth_from_json(nlohmann::json::array(), &error));
  EXPECT_FALSE(error.empty());
  error.clear();
  EXPECT_FALSE(io::scene_truth_from_json({{"format", "camruler.measure"}}, &error));
  EXPECT_NE(error.find("format"), std::string::npos);
  nlohmann::json j = io::scene_truth_to_json(compute_truth(scene_with_sheet(0)));
  j.erase("sheets");
  error.clear();
  EXPECT_FALSE(io::scene_truth_from_json(j, &error));
  EXPECT_NE(error.find("sheets"), std::string::npos);
}

TEST(SynthCommand, WritesImagesAndTruth) {
  if (!std::filesystem::exists(CAMRULER_BINARY))
    GTEST_SKIP() << "the camruler program is not built (" << CAMRULER_BINARY << ")";
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("camruler_synth_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const std::string cmd = std::string(CAMRULER_BINARY) + " synth --out " + dir.string() +
                          " --count 2 --seed 3 --size 320x240 --boxes 1 > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (const char* name : {"scene_0000", "scene_0001"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / (std::string(name) + ".jpg")));
    std::ifstream f(dir / (std::string(name) + ".truth.json"));
    const auto truth = io::scene_truth_from_json(nlohmann::json::parse(f));
    ASSERT_TRUE(truth);
    EXPECT_EQ(truth->image_size, cv::Size(320, 240));
  }
  const std::string bad =
      std::string(CAMRULER_BINARY) + " synth --out " + dir.string() + " --size 12 2> /dev/null";
  const int rc = std::system(bad.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace camruler::synth
