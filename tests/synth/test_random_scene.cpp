// random_scene: valid, varied and reproducible scenes.
#include "camruler/synth/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace camruler::synth {
namespace {

double segment_distance(const cv::Point2d& p, const cv::Point2d& a, const cv::Point2d& b) {
  const cv::Point2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.dot(ab), 0.0, 1.0);
  return cv::norm(p - (a + t * ab));
}

bool contains(const std::vector<cv::Point2d>& poly, const cv::Point2d& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y > p.y) != (poly[j].y > p.y) &&
        p.x < poly[i].x + (p.y - poly[i].y) * (poly[j].x - poly[i].x) / (poly[j].y - poly[i].y))
      in = !in;
  return in;
}

// Distance between two disjoint polygons (0 when one holds a vertex of the other).
double polygon_distance(const std::vector<cv::Point2d>& a, const std::vector<cv::Point2d>& b) {
  double best = 1e18;
  for (int pass = 0; pass < 2; ++pass) {
    const auto& p = pass ? b : a;
    const auto& q = pass ? a : b;
    for (const auto& v : p) {
      if (contains(q, v)) return 0;
      for (size_t i = 0; i < q.size(); ++i)
        best = std::min(best, segment_distance(v, q[i], q[(i + 1) % q.size()]));
    }
  }
  return best;
}

std::vector<std::vector<cv::Point2d>> footprints(const SceneSpec& s) {
  std::vector<std::vector<cv::Point2d>> out;
  for (const auto& f : s.flat_objects) out.push_back(f.outline_in_world);
  for (const auto& b : s.boxes) out.push_back(box_footprint_in_world(b));
  return out;
}

double area(const std::array<cv::Point2d, 4>& p) {
  double a = 0;
  for (int i = 0; i < 4; ++i) a += p[i].x * p[(i + 1) % 4].y - p[(i + 1) % 4].x * p[i].y;
  return std::abs(a) / 2;
}

class RandomSceneTilt : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(RandomSceneTilt, SheetInViewWithMarginAndObjectsApart) {
  RandomSceneOptions o;
  o.min_tilt_deg = GetParam().first;
  o.max_tilt_deg = GetParam().second;
  o.max_boxes = 2;
  o.allow_distortion = true;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    const SceneSpec s = random_scene(o, seed);
    const SceneTruth t = compute_truth(s);
    ASSERT_EQ(t.sheet_corners_in_image.size(), 1u);
    for (const auto& c : t.sheet_corners_in_image[0]) {
      EXPECT_GE(c.x, 0.03 * o.width - 1e-9) << "seed " << seed;
      EXPECT_GE(c.y, 0.03 * o.height - 1e-9) << "seed " << seed;
      EXPECT_LE(c.x, 0.97 * o.width + 1e-9) << "seed " << seed;
      EXPECT_LE(c.y, 0.97 * o.height + 1e-9) << "seed " << seed;
    }
    const double coverage = area(t.sheet_corners_in_image[0]) / (o.width * o.height);
    EXPECT_GE(coverage, 0.2) << "seed " << seed;
    EXPECT_LE(coverage, 0.65) << "seed " << seed;
    EXPECT_GE(t.tilt_deg, o.min_tilt_deg - 1e-6);
    EXPECT_LE(t.tilt_deg, o.max_tilt_deg + 1e-6);
    EXPECT_GE(s.camera.fx, 0.8 * o.width);
    EXPECT_LE(s.camera.fx, 1.3 * o.width);
    EXPECT_GE(s.flat_objects.size(), 2u);
    EXPECT_GE(s.boxes.size(), 1u);
    EXPECT_LE(s.boxes.size(), 2u);
    EXPECT_EQ(t.objects.size(), s.flat_objects.size() + s.boxes.size());
    const auto fp = footprints(s);
    for (size_t i = 0; i < fp.size(); ++i)
      for (size_t j = i + 1; j < fp.size(); ++j)
        EXPECT_GE(polygon_distance(fp[i], fp[j]), 8 - 1e-6) << "seed " << seed;
    for (const ObjectTruth& obj : t.objects) {
      EXPECT_FALSE(obj.overhangs_sheet);
      // On the sheet, at least 8 mm from its edges.
      EXPECT_GE(obj.metrics.centroid_mm.x, 8);
      EXPECT_GE(obj.metrics.centroid_mm.y, 8);
      EXPECT_GE(obj.metrics.length_mm, 10);
      EXPECT_LE(obj.metrics.length_mm, 120.5);
    }
    for (const auto& f : s.flat_objects)
      for (const auto& p : f.outline_in_world) {
        const cv::Point2d q = s.sheets[0].sheet_from_world(p);
        EXPECT_GE(std::min(q.x, q.y), 8 - 1e-9);
        EXPECT_GE(std::min(210 - q.x, 297 - q.y), 8 - 1e-9);
      }
  }
}

INSTANTIATE_TEST_SUITE_P(Tilts, RandomSceneTilt,
                         ::testing::Values(std::pair{0.0, 0.0}, std::pair{5.0, 25.0},
                                           std::pair{40.0, 50.0}));

TEST(RandomScene, OverhangMakesAboutOneObjectInThreeCrossTheEdge) {
  RandomSceneOptions o;
  o.allow_overhang = true;
  int objects = 0, overhanging = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const SceneTruth t = compute_truth(random_scene(o, seed));
    for (const auto& obj : t.objects) {
      ++objects;
      overhanging += obj.overhangs_sheet;
    }
  }
  ASSERT_GT(objects, 60);
  EXPECT_GT(overhanging, objects / 6);
  EXPECT_LT(overhanging, objects / 2);
}

TEST(RandomScene, SameSeedSameSceneOtherSeedOtherScene) {
  RandomSceneOptions o;
  o.max_boxes = 1;
  const SceneSpec a = random_scene(o, 77), b = random_scene(o, 77), c = random_scene(o, 78);
  EXPECT_EQ(a.camera.fx, b.camera.fx);
  EXPECT_EQ(a.camera.cam_from_world.translation, b.camera.cam_from_world.translation);
  ASSERT_EQ(a.flat_objects.size(), b.flat_objects.size());
  for (size_t i = 0; i < a.flat_objects.size(); ++i)
    EXPECT_EQ(a.flat_objects[i].outline_in_world, b.flat_objects[i].outline_in_world);
  EXPECT_EQ(a.texture_seed, b.texture_seed);
  EXPECT_NE(a.camera.cam_from_world.translation, c.camera.cam_from_world.translation);
}

TEST(RandomScene, LightingIsTheRequestedOneOrDrawnFromAllFive) {
  RandomSceneOptions o;
  o.lighting = Lighting::kDim;
  EXPECT_EQ(random_scene(o, 3).lighting, Lighting::kDim);
  o.lighting.reset();
  int seen[5] = {0, 0, 0, 0, 0};
  for (uint64_t seed = 0; seed < 60; ++seed) ++seen[int(random_scene(o, seed).lighting)];
  for (int i = 0; i < 5; ++i) EXPECT_GT(seen[i], 3) << lighting_name(kAllLightings[i]);
}

TEST(RandomScene, SmallReferencesGetObjectsAroundThem) {
  for (const char* ref : {"disc:24.26", "card"}) {
    RandomSceneOptions o;
    o.reference = *parse_reference_spec(ref);
    const SceneSpec s = random_scene(o, 12);
    const SceneTruth t = compute_truth(s);
    EXPECT_GE(s.flat_objects.size(), 2u) << ref;
    for (const auto& c : t.sheet_corners_in_image[0]) {
      EXPECT_GT(c.x, 0);
      EXPECT_LT(c.x, o.width);
    }
  }
}

}  // namespace
}  // namespace camruler::synth
