// solid_scene: boxes, standing and lying cylinders of many sizes and nothing flat, reproducible
// from a seed, and the scene kind's name round-trips.
#include "camruler/synth/scene.h"
#include "camruler/synth/wide_scene.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace camruler::synth {
namespace {

TEST(SolidScene, OnlySolidsOfManySizes) {
  RandomSceneOptions o;
  o.min_tilt_deg = 15, o.max_tilt_deg = 50;
  int boxes = 0, standing = 0, lying = 0, lids = 0;
  double tallest_box = 0, thinnest_lying = 1e9;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const SceneSpec s = solid_scene(o, seed);
    EXPECT_TRUE(s.flat_objects.empty());
    const size_t items = s.boxes.size() + s.cylinders.size();
    EXPECT_GE(items, 1u);
    EXPECT_LE(items, 3u);
    boxes += int(s.boxes.size());
    for (const auto& b : s.boxes) tallest_box = std::max(tallest_box, b.height_mm);
    for (const auto& c : s.cylinders) {
      if (c.lying) {
        ++lying;
        thinnest_lying = std::min(thinnest_lying, c.diameter_mm);
      } else {
        ++standing;
        lids += c.length_mm <= 20;
      }
    }
  }
  EXPECT_GT(boxes, 5);
  EXPECT_GT(standing, 5);
  EXPECT_GT(lying, 5);
  EXPECT_GT(lids, 0);             // jar lids, about 1 cm tall
  EXPECT_GT(tallest_box, 60);     // taller than the wide scenes' boxes
  EXPECT_LT(thinnest_lying, 20);  // pens
}

TEST(SolidScene, ASeedReproducesItsScene) {
  const RandomSceneOptions o;
  const SceneSpec a = scene_of_kind(SceneKind::kSolid, o, 9), b = solid_scene(o, 9);
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  ASSERT_EQ(a.cylinders.size(), b.cylinders.size());
  for (size_t i = 0; i < a.cylinders.size(); ++i)
    EXPECT_EQ(a.cylinders[i].diameter_mm, b.cylinders[i].diameter_mm);
  for (size_t i = 0; i < a.boxes.size(); ++i) EXPECT_EQ(a.boxes[i].height_mm, b.boxes[i].height_mm);
}

TEST(SolidScene, KindNameRoundTrips) {
  EXPECT_EQ(parse_scene_kind("solid"), SceneKind::kSolid);
  EXPECT_STREQ(scene_kind_name(SceneKind::kSolid), "solid");
  EXPECT_FALSE(parse_scene_kind("solids"));
}

}  // namespace
}  // namespace camruler::synth
