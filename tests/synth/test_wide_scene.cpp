// wide_scene: every condition appears, a seed reproduces its scene, and the new scene parts
// (cylinders, printed patches, table surfaces, coloured light) render where the truth says.
#include "camruler/synth/scene.h"
#include "camruler/synth/wide_scene.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <set>

namespace camruler::synth {
namespace {

bool contains(const std::vector<cv::Point2d>& polygon, const cv::Point2d& p) {
  std::vector<cv::Point2f> f(polygon.begin(), polygon.end());
  return cv::pointPolygonTest(f, cv::Point2f(p), false) > 0;
}

// Smallest distance from a vertex of `a` to an edge of `b`.
double outline_distance(const std::vector<cv::Point2d>& a, const std::vector<cv::Point2d>& b) {
  double best = 1e18;
  for (const auto& p : a)
    for (size_t k = 0; k < b.size(); ++k) {
      const cv::Point2d u = b[k], v = b[(k + 1) % b.size()], e = v - u;
      const double t = std::clamp((p - u).dot(e) / std::max(e.dot(e), 1e-18), 0.0, 1.0);
      best = std::min(best, cv::norm(p - (u + t * e)));
    }
  return best;
}

TEST(WideScene, ASeedReproducesItsScene) {
  const RandomSceneOptions o;
  const SceneSpec a = wide_scene(o, 77), b = wide_scene(o, 77), c = wide_scene(o, 78);
  ASSERT_EQ(a.flat_objects.size(), b.flat_objects.size());
  for (size_t i = 0; i < a.flat_objects.size(); ++i)
    EXPECT_EQ(a.flat_objects[i].outline_in_world, b.flat_objects[i].outline_in_world);
  EXPECT_EQ(a.cylinders.size(), b.cylinders.size());
  EXPECT_EQ(a.table, b.table);
  EXPECT_EQ(a.light_tint, b.light_tint);
  EXPECT_EQ(a.camera.cam_from_world.rotation, b.camera.cam_from_world.rotation);
  EXPECT_NE(a.camera.cam_from_world.rotation, c.camera.cam_from_world.rotation);
}

TEST(WideScene, TheDefaultGeneratorIsUntouched) {
  // random_scene draws none of the wide conditions, so its scenes stay as they were.
  RandomSceneOptions o;
  o.max_boxes = 3;
  o.allow_light_table = true;
  for (uint64_t seed = 1; seed < 20; ++seed) {
    const SceneSpec s = random_scene(o, seed);
    EXPECT_EQ(s.table, TableSurface::kAuto);
    EXPECT_TRUE(s.cylinders.empty());
    EXPECT_FALSE(s.flat_shadows);
    EXPECT_EQ(s.light_tint, cv::Vec3d(1, 1, 1));
    EXPECT_EQ(s.glare_level, 0);
    for (const auto& f : s.flat_objects) EXPECT_TRUE(f.patches.empty());
  }
  EXPECT_EQ(scene_of_kind(SceneKind::kDefault, o, 5).flat_objects.size(),
            random_scene(o, 5).flat_objects.size());
}

TEST(WideScene, SixtyScenesHoldEveryCondition) {
  std::set<std::string> tables, kinds;
  int tinted = 0, glare = 0, id_cards = 0, pale = 0, similar_coins = 0, over_corner = 0,
      across_edge = 0, touching = 0;
  RandomSceneOptions o;
  o.max_tilt_deg = 40;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    const SceneSpec s = wide_scene(o, seed);
    const SceneTruth t = compute_truth(s);
    tables.insert(t.table);
    tinted += s.light_tint != cv::Vec3d(1, 1, 1);
    glare += s.glare_level > 0;
    for (const auto& obj : t.objects) kinds.insert(obj.kind);
    const SheetPlacement& sheet = s.sheets.front();
    const cv::Vec3d paper = sheet.paper_bgr;
    std::vector<double> coin_diameters;
    for (const FlatObject& f : s.flat_objects) {
      id_cards += f.patches.size() == 3;
      pale += f.patches.empty() && cv::norm(f.bgr - paper) < 40;
      if (f.kind == "disc")
        coin_diameters.push_back(compute_shape_metrics(f.outline_in_world).length_mm);
      std::vector<cv::Point2d> in_sheet;
      for (const auto& p : f.outline_in_world) in_sheet.push_back(sheet.sheet_from_world(p));
      for (const cv::Point2d c :
           {cv::Point2d(0, 0), cv::Point2d(210, 0), cv::Point2d(210, 297), cv::Point2d(0, 297)})
        over_corner += contains(in_sheet, c);
    }
    for (const auto& obj : t.objects) across_edge += obj.overhangs_sheet;
    if (coin_diameters.size() >= 2) {
      const auto [lo, hi] = std::minmax_element(coin_diameters.begin(), coin_diameters.end());
      similar_coins += *hi / *lo < 1.16;
    }
    for (size_t i = 0; i < s.flat_objects.size(); ++i)
      for (size_t j = i + 1; j < s.flat_objects.size(); ++j) {
        touching += outline_distance(s.flat_objects[i].outline_in_world,
                                     s.flat_objects[j].outline_in_world) < 1e-6;
      }
  }
  EXPECT_EQ(tables, (std::set<std::string>{"wood", "cloth", "light", "white-desk", "beige",
                                           "speckled-stone"}));
  for (const char* kind :
       {"card", "note", "box", "cylinder_standing", "cylinder_lying", "disc", "rectangle"})
    EXPECT_TRUE(kinds.count(kind)) << kind;
  EXPECT_GT(tinted, 5);
  EXPECT_GT(glare, 5);
  EXPECT_GT(id_cards, 3);
  EXPECT_GT(pale, 3);
  EXPECT_GT(similar_coins, 2);
  EXPECT_GT(over_corner, 2);
  EXPECT_GT(across_edge, 2);
  EXPECT_GT(touching, 2);
}

// Straight down from 500 mm at f = 1000 px over a plain table, no noise, blur or JPEG.
SceneSpec top_down_scene() {
  SceneSpec s;
  s.camera = look_at({0, 0, 500}, {0, 0, 0}, 0, 1000, 640, 480);
  s.lighting = Lighting::kControlled;
  s.table = TableSurface::kWhiteDesk;
  s.noise_sigma = 0;
  s.blur_sigma_px = 0;
  s.jpeg_quality = 0;
  s.light_dir_in_world = {0, 0, 1};
  return s;
}

cv::Vec3d pixel(const cv::Mat& bgr, double x, double y) {
  const cv::Vec3b v = bgr.at<cv::Vec3b>(int(std::lround(y)), int(std::lround(x)));
  return {double(v[0]), double(v[1]), double(v[2])};
}

TEST(WideSceneRender, AStandingCylinderCoversItsTopCapAndNoMore) {
  SceneSpec s = top_down_scene();
  CylinderObject can;
  can.diameter_mm = 40;
  can.length_mm = 50;
  can.bgr = {200, 40, 40};
  s.cylinders.push_back(can);
  const RenderedScene r = render_scene(s);
  // The top cap (z = 50) has radius 20 * 1000 / 450 = 44.4 px around the image centre.
  const cv::Point2d c = *s.camera.project({0, 0, 0});
  EXPECT_LT(cv::norm(pixel(r.bgr, c.x + 42, c.y) - cv::Vec3d(200, 40, 40)), 40);
  EXPECT_GT(cv::norm(pixel(r.bgr, c.x + 47, c.y) - cv::Vec3d(200, 40, 40)), 150);
  ASSERT_EQ(r.truth.objects.size(), 1u);
  EXPECT_EQ(r.truth.objects[0].kind, "cylinder_standing");
  EXPECT_DOUBLE_EQ(r.truth.objects[0].height_mm, 50);
  EXPECT_NEAR(r.truth.objects[0].metrics.length_mm, 40, 0.01);
  EXPECT_NEAR(
      cv::boundingRect(std::vector<cv::Point2f>(r.truth.objects[0].silhouette_in_image.begin(),
                                                r.truth.objects[0].silhouette_in_image.end()))
          .width,
      2 * 44.4, 2);
}

TEST(WideSceneRender, ALyingCylinderCastsAShadowAwayFromTheLight) {
  SceneSpec s = top_down_scene();
  s.light_dir_in_world = {1, 0, 1};  // light from +x, 45 degrees up
  CylinderObject battery;
  battery.lying = true;
  battery.diameter_mm = 20;
  battery.length_mm = 80;
  battery.yaw_rad = CV_PI / 2;  // axis along y
  s.cylinders.push_back(battery);
  const RenderedScene r = render_scene(s);
  const cv::Point2d shadow = *s.camera.project({-15, 0, 0}), lit = *s.camera.project({15, 0, 0});
  const double shadow_level = cv::sum(pixel(r.bgr, shadow.x, shadow.y))[0];
  const double lit_level = cv::sum(pixel(r.bgr, lit.x, lit.y))[0];
  EXPECT_LT(shadow_level, 0.8 * lit_level);
  EXPECT_EQ(r.truth.objects[0].kind, "cylinder_lying");
  EXPECT_NEAR(r.truth.objects[0].metrics.length_mm, 80, 0.01);
  EXPECT_NEAR(r.truth.objects[0].metrics.width_mm, 20, 0.01);
}

TEST(WideSceneRender, PrintedPatchesShowOnTheCard) {
  SceneSpec s = top_down_scene();
  FlatObject card;
  card.outline_in_world = {{-40, -25}, {40, -25}, {40, 25}, {-40, 25}};
  card.bgr = {240, 240, 240};
  card.patches.push_back({{{-40, 10}, {40, 10}, {40, 25}, {-40, 25}}, {20, 200, 240}});
  s.flat_objects.push_back(card);
  const RenderedScene r = render_scene(s);
  const cv::Point2d band = *s.camera.project({0, 18, 0.3}), body = *s.camera.project({0, -10, 0.3});
  EXPECT_LT(cv::norm(pixel(r.bgr, band.x, band.y) - cv::Vec3d(20, 200, 240)), 40);
  EXPECT_GT(pixel(r.bgr, body.x, body.y)[0], 180);  // white part: blue channel high
}

TEST(WideSceneRender, ColouredLightTintsThePaper) {
  SceneSpec s = top_down_scene();
  s.table = TableSurface::kWhiteDesk;
  const cv::Vec3d neutral = pixel(render_scene(s).bgr, 320, 240);
  s.light_tint = {0.6, 0.85, 1.25};
  const cv::Vec3d orange = pixel(render_scene(s).bgr, 320, 240);
  EXPECT_LT(orange[0], 0.7 * neutral[0]);
  EXPECT_GE(orange[2], std::min(255.0, neutral[2]) - 1);
}

TEST(TableSurface, NamesRoundTripAndAutoResolvesAsRendered) {
  for (TableSurface t :
       {TableSurface::kAuto, TableSurface::kWood, TableSurface::kCloth, TableSurface::kLight,
        TableSurface::kWhiteDesk, TableSurface::kBeige, TableSurface::kSpeckledStone})
    EXPECT_EQ(parse_table_surface(table_surface_name(t)), t);
  EXPECT_FALSE(parse_table_surface("marble"));
  SceneSpec s;
  s.light_table = true;
  EXPECT_EQ(resolved_table_surface(s), TableSurface::kLight);
  s.table = TableSurface::kBeige;
  EXPECT_EQ(resolved_table_surface(s), TableSurface::kBeige);
  s.table = TableSurface::kAuto;
  s.light_table = false;
  const TableSurface r = resolved_table_surface(s);
  EXPECT_TRUE(r == TableSurface::kWood || r == TableSurface::kCloth);
}

}  // namespace
}  // namespace camruler::synth
