#include "camruler/io/synth_gt_json.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace camruler::io {
namespace {

nlohmann::json small_scene() {
  return nlohmann::json::parse(R"({
    "schema": "synth-gt/1", "image": "0007.jpg",
    "sheet": {"corners_px": [[10, 20], [110, 20], [110, 160], [10, 160]]},
    "table": {"texture": "speckle"},
    "photometric": {"condition": "dim"},
    "camera": {"tilt_deg": 22.5},
    "objects": [
      {"shape": "box", "silhouette_px": [[0, 0], [4, 0], [4, 3]],
       "dims_mm": {"length": 60, "width": 40, "height": 30},
       "measurable": {"length_mm": 60.5, "width_mm": 40.25},
       "truncated": true, "visible_fraction_unoccluded": 0.5}
    ]})");
}

TEST(SynthGtJson, ReadsTheFieldsTheScorerUses) {
  std::string error;
  auto scene = true_scene_from_synth_gt(small_scene(), &error);
  ASSERT_TRUE(scene) << error;
  EXPECT_EQ(scene->name, "0007.jpg");
  EXPECT_EQ(scene->sheet_corners_px[2], cv::Point2d(110, 160));
  EXPECT_EQ(scene->texture, "speckle");
  EXPECT_EQ(scene->lighting, "dim");
  EXPECT_DOUBLE_EQ(scene->tilt_deg, 22.5);
  ASSERT_EQ(scene->objects.size(), 1u);
  const auto& o = scene->objects[0];
  EXPECT_EQ(o.shape, "box");
  EXPECT_EQ(o.silhouette_px.size(), 3u);
  EXPECT_DOUBLE_EQ(o.length_mm, 60.5);
  EXPECT_DOUBLE_EQ(o.width_mm, 40.25);
  EXPECT_DOUBLE_EQ(o.height_mm, 30);
  EXPECT_TRUE(o.truncated);
  EXPECT_DOUBLE_EQ(o.visible_fraction, 0.5);
}

TEST(SynthGtJson, RefusesAnotherSchemaOrAMissingField) {
  std::string error;
  auto j = small_scene();
  j["schema"] = "camruler.scene_truth";
  EXPECT_FALSE(true_scene_from_synth_gt(j, &error));
  EXPECT_NE(error.find("synth-gt/1"), std::string::npos) << error;
  j = small_scene();
  j["objects"][0].erase("measurable");
  EXPECT_FALSE(true_scene_from_synth_gt(j, &error));
  j = small_scene();
  j["sheet"]["corners_px"].erase(3);
  EXPECT_FALSE(true_scene_from_synth_gt(j, &error));
  EXPECT_FALSE(true_scene_from_synth_gt(nlohmann::json::array(), &error));
}

TEST(SynthGtJson, ReadsEveryMonoDevScene) {
  const std::filesystem::path dir = std::string(CAMRULER_SHARED_DIR) + "/data/mono_dev/hard";
  if (!std::filesystem::exists(dir / "0000.json"))
    GTEST_SKIP() << "needs ../shared/data/mono_dev (the independent renders)";
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".json" || !std::isdigit(uint8_t(name[0]))) continue;
    std::ifstream in(e.path());
    std::string error;
    auto scene = true_scene_from_synth_gt(nlohmann::json::parse(in), &error);
    ASSERT_TRUE(scene) << name << ": " << error;
    EXPECT_FALSE(scene->objects.empty()) << name;
    for (const auto& o : scene->objects) EXPECT_GE(o.silhouette_px.size(), 3u) << name;
  }
}

}  // namespace
}  // namespace camruler::io
