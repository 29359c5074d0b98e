// render_scene: the image shows the scene where the truth says it is.
#include "camruler/synth/scene.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace camruler::synth {
namespace {

// A straight-down controlled scene with an A4 sheet, no noise, blur or JPEG.
SceneSpec clean_scene() {
  SceneSpec s;
  s.camera = look_at({0, 0, 700}, {0, 0, 0}, 0, 1000, 800, 600);
  SheetPlacement sheet;
  sheet.yaw_rad = 0.2;
  sheet.corner_in_world = {0, 0};
  sheet.corner_in_world = -sheet.world_from_sheet({105, 148.5});
  s.sheets.push_back(sheet);
  s.lighting = Lighting::kControlled;
  s.noise_sigma = 0;
  s.blur_sigma_px = 0;
  s.jpeg_quality = 0;
  s.texture_seed = 4;
  return s;
}

double gray_at(const cv::Mat& bgr, const cv::Point2d& p) {
  cv::Mat patch;
  cv::getRectSubPix(bgr, cv::Size(1, 1), cv::Point2f(float(p.x), float(p.y)), patch, CV_32F);
  const cv::Vec3f v = patch.at<cv::Vec3f>(0, 0);
  return (v[0] + v[1] + v[2]) / 3.0;
}

cv::Vec3d bgr_at(const cv::Mat& bgr, const cv::Point2d& p) {
  const cv::Vec3b v = bgr.at<cv::Vec3b>(int(std::lround(p.y)), int(std::lround(p.x)));
  return {double(v[0]), double(v[1]), double(v[2])};
}

void expect_corners_where_truth_says(const SceneSpec& spec) {
  const RenderedScene scene = render_scene(spec);
  ASSERT_EQ(scene.truth.sheet_corners_in_image.size(), 1u);
  const auto& corners = scene.truth.sheet_corners_in_image[0];
  cv::Point2d centroid(0, 0);
  for (const auto& c : corners) centroid += c * 0.25;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d dir = (centroid - corners[i]) * (1.0 / cv::norm(centroid - corners[i]));
    EXPECT_GT(gray_at(scene.bgr, corners[i] + 3 * dir), 200) << "corner " << i << " inside";
    EXPECT_LT(gray_at(scene.bgr, corners[i] - 3 * dir), 170) << "corner " << i << " outside";
  }
  // Each edge's midpoint: the half-way level between paper and table is crossed within a
  // fraction of a pixel of the projected edge (checks the distortion inversion too).
  const SheetPlacement& sheet = spec.sheets[0];
  const cv::Point2d in_sheet[4] = {{0, 0}, {210, 0}, {210, 297}, {0, 297}};
  for (int e = 0; e < 4; ++e) {
    const cv::Point2d a = in_sheet[e], b = in_sheet[(e + 1) % 4];
    const cv::Point2d m = (a + b) * 0.5, along = (b - a) * (1.0 / cv::norm(b - a));
    auto image_of = [&](const cv::Point2d& q) {
      const cv::Point2d w = sheet.world_from_sheet(q);
      return *spec.camera.project({w.x, w.y, 0});
    };
    const cv::Point2d pm = image_of(m);
    const cv::Point2d tangent = image_of(m + along) - image_of(m - along);
    cv::Point2d normal(-tangent.y, tangent.x);
    normal *= 1.0 / cv::norm(normal);
    if ((centroid - pm).dot(normal) < 0) normal = -normal;  // towards the paper
    const double inside = gray_at(scene.bgr, pm + 4 * normal);
    const double outside = gray_at(scene.bgr, pm - 4 * normal);
    const double half = (inside + outside) / 2;
    double crossing = 99;
    for (double s = -4; s < 4; s += 0.02) {
      const double g0 = gray_at(scene.bgr, pm + s * normal);
      const double g1 = gray_at(scene.bgr, pm + (s + 0.02) * normal);
      if (g0 < half && g1 >= half) {
        crossing = s + 0.02 * (half - g0) / (g1 - g0);
        break;
      }
    }
    EXPECT_NEAR(crossing, 0.0, 0.15) << "edge " << e;
  }
}

TEST(RenderScene, SheetCornersAndEdgesLandWhereTruthSays) {
  expect_corners_where_truth_says(clean_scene());
}

TEST(RenderScene, SheetCornersAndEdgesLandWhereTruthSaysWithTiltAndDistortion) {
  SceneSpec s = clean_scene();
  const double tilt = 28 * CV_PI / 180;
  s.camera = look_at({300 * std::sin(tilt), -600 * std::sin(tilt), 671 * std::cos(tilt)},
                     {10, -5, 0}, 0.4, 1000, 800, 600);
  s.camera.distortion = {-0.22, 0.05, 0.001, -0.0007, 0};
  expect_corners_where_truth_says(s);
}

TEST(RenderScene, ImageHasTheCameraSizeAndType) {
  SceneSpec s = clean_scene();
  s.camera.width = 321;
  s.camera.height = 203;
  s.jpeg_quality = 80;
  const RenderedScene scene = render_scene(s);
  EXPECT_EQ(scene.bgr.cols, 321);
  EXPECT_EQ(scene.bgr.rows, 203);
  EXPECT_EQ(scene.bgr.type(), CV_8UC3);
  EXPECT_FALSE(scene.jpeg.empty());
}

TEST(RenderScene, BoxTopShowsWhereProjectedAndSidesAreShadedDifferently) {
  SceneSpec s = clean_scene();
  BoxObject box;
  box.center_in_world = {30, 20};
  box.yaw_rad = 0;
  box.length_mm = 60;
  box.width_mm = 40;
  box.height_mm = 30;
  box.bgr = {160, 90, 60};
  s.boxes.push_back(box);
  // Seen from the +x side, so that the +x face shows.
  const double tilt = 35 * CV_PI / 180;
  s.camera = look_at({30 + 700 * std::sin(tilt), 20, 700 * std::cos(tilt)}, {30, 20, 15}, 0, 1000,
                     800, 600);
  const RenderedScene scene = render_scene(s);
  const cv::Point2d top = *s.camera.project({30, 20, 30});
  const cv::Point2d side = *s.camera.project({60, 20, 15});
  const cv::Vec3d top_bgr = bgr_at(scene.bgr, top), side_bgr = bgr_at(scene.bgr, side);
  // The top faces up: irradiance 1 (up to a little vignetting).
  EXPECT_NEAR(top_bgr[0], 160, 12);
  EXPECT_NEAR(top_bgr[1], 90, 8);
  EXPECT_NEAR(top_bgr[2], 60, 6);
  // The +x face gets (0.7 + 0.3 n.L) / (0.7 + 0.3 L_z), about 0.8 of the top.
  EXPECT_GT(top_bgr[0] - side_bgr[0], 15);
  EXPECT_LT(side_bgr[0] / top_bgr[0], 0.9);
  EXPECT_GT(side_bgr[0] / top_bgr[0], 0.7);
  ASSERT_EQ(scene.truth.objects.size(), 1u);
  EXPECT_TRUE(scene.truth.objects[0].bbox_in_image.contains(top));
  EXPECT_TRUE(scene.truth.objects[0].bbox_in_image.contains(side));
  EXPECT_DOUBLE_EQ(scene.truth.objects[0].height_mm, 30);
}

TEST(RenderScene, BoxCastsAShadowAwayFromTheLight) {
  SceneSpec s = clean_scene();
  s.sheets[0].yaw_rad = 0;
  s.sheets[0].corner_in_world = {-105, -148.5};
  s.light_dir_in_world = {0.5, 0, 1};
  BoxObject box;
  box.center_in_world = {30, 20};
  box.length_mm = 60;
  box.width_mm = 40;
  box.height_mm = 60;
  s.boxes.push_back(box);
  const RenderedScene scene = render_scene(s);
  // The shadow reaches 30 mm beyond the box's -x face (x = 0); compare with a lit point.
  const double shadowed = gray_at(scene.bgr, *s.camera.project({-20, 20, 0}));
  const double lit = gray_at(scene.bgr, *s.camera.project({-20, 70, 0}));
  const double towards_light = gray_at(scene.bgr, *s.camera.project({67, 20, 0}));
  EXPECT_NEAR(shadowed / lit, 0.7 / (0.7 + 0.3 * 1 / std::sqrt(1.25)), 0.05);
  EXPECT_NEAR(towards_light / lit, 1.0, 0.03);
}

TEST(RenderScene, FlatObjectShowsItsColourInsideAndPaperOutside) {
  SceneSpec s = clean_scene();
  FlatObject card;
  card.kind = "rectangle";
  card.outline_in_world = {{-40, -25}, {40, -25}, {40, 25}, {-40, 25}};
  card.bgr = {30, 40, 150};
  s.flat_objects.push_back(card);
  const RenderedScene scene = render_scene(s);
  const cv::Vec3d inside = bgr_at(scene.bgr, *s.camera.project({37, 22, 0.3}));
  EXPECT_NEAR(inside[0], 30, 5);
  EXPECT_NEAR(inside[2], 150, 8);
  EXPECT_GT(gray_at(scene.bgr, *s.camera.project({44, 22, 0})), 200);
}

TEST(RenderScene, EveryLightingRendersAPlausibleSheet) {
  for (Lighting l : kAllLightings) {
    SceneSpec s = clean_scene();
    s.lighting = l;
    const RenderedScene scene = render_scene(s);
    const double centre = gray_at(scene.bgr, {400, 300});
    const double table = gray_at(scene.bgr, {10, 10});
    EXPECT_GT(centre, table + 20) << lighting_name(l);
    EXPECT_EQ(scene.truth.lighting, lighting_name(l));
  }
}

TEST(RenderScene, SameSpecGivesTheSameImage) {
  RandomSceneOptions o;
  o.width = 320;
  o.height = 240;
  o.max_boxes = 1;
  const RenderedScene a = render_scene(random_scene(o, 5));
  const RenderedScene b = render_scene(random_scene(o, 5));
  const RenderedScene c = render_scene(random_scene(o, 6));
  EXPECT_EQ(cv::norm(a.bgr, b.bgr, cv::NORM_INF), 0);
  EXPECT_EQ(a.jpeg, b.jpeg);
  EXPECT_GT(cv::norm(a.bgr, c.bgr, cv::NORM_L1), 0);
}

}  // namespace
}  // namespace camruler::synth
