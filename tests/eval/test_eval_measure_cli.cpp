// `camruler eval measure --dataset`: a generated scene whose truth is written in the independent
// renderer's synth-gt/1 format is scored end to end; bad sources give their exit codes.
#include "camruler/synth/scene.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace camruler {
namespace {

namespace fs = std::filesystem;

nlohmann::json point(const cv::Point2d& p) {
  return nlohmann::json::array({p.x, p.y});
}

// The parts of synth-gt/1 that the scorer reads, from the repository's own truth.
nlohmann::json synth_gt_of(const synth::SceneTruth& t, const std::string& image) {
  nlohmann::json corners = nlohmann::json::array(), objects = nlohmann::json::array();
  for (const auto& c : t.sheet_corners_in_image.front()) corners.push_back(point(c));
  for (const auto& o : t.objects) {
    nlohmann::json silhouette = nlohmann::json::array();
    for (const auto& p : o.silhouette_in_image) silhouette.push_back(point(p));
    objects.push_back(
        {{"shape", o.kind},
         {"silhouette_px", silhouette},
         {"dims_mm", {{"height", o.height_mm}}},
         {"measurable", {{"length_mm", o.metrics.length_mm}, {"width_mm", o.metrics.width_mm}}},
         {"truncated", !o.fully_visible},
         {"visible_fraction_unoccluded", 1.0}});
  }
  return {{"schema", "synth-gt/1"},
          {"image", image},
          {"sheet", {{"corners_px", corners}}},
          {"table", {{"texture", "wood"}}},
          {"photometric", {{"condition", t.lighting}}},
          {"camera", {{"tilt_deg", t.tilt_deg}}},
          {"objects", objects}};
}

struct CommandResult {
  int exit_code = -1;
  std::string output;
};

CommandResult run(const std::string& args) {
  CommandResult r;
  const std::string cmd = std::string(CAMRULER_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) r.output.append(buffer, n);
  r.exit_code = WEXITSTATUS(pclose(pipe));
  return r;
}

TEST(EvalMeasureCli, ScoresASynthGtFolder) {
  if (!fs::exists(CAMRULER_BINARY))
    GTEST_SKIP() << "the camruler program is not built (" << CAMRULER_BINARY << ")";
  const fs::path dir =
      fs::temp_directory_path() / ("camruler_eval_cli_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  synth::RandomSceneOptions o;
  o.width = 800;
  o.height = 600;
  o.lighting = synth::Lighting::kControlled;
  o.min_flat_objects = o.max_flat_objects = 2;
  const synth::RenderedScene scene = synth::render_scene(synth::random_scene(o, 11));
  ASSERT_FALSE(scene.jpeg.empty());
  std::ofstream(dir / "0000.jpg", std::ios::binary)
      .write(reinterpret_cast<const char*>(scene.jpeg.data()), std::streamsize(scene.jpeg.size()));
  std::ofstream(dir / "0000.json") << synth_gt_of(scene.truth, "0000.jpg").dump();
  std::ofstream(dir / "index.json") << "{}";  // not a scene: left out

  const CommandResult r = run("eval measure --per-scene --dataset " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(": 1 scenes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sheet found             1/1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("confident wrong sheets  0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("flat objects            2/2 matched"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0000.jpg wood controlled"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(EvalMeasureCli, BadSourcesGiveTheirExitCodes) {
  if (!fs::exists(CAMRULER_BINARY))
    GTEST_SKIP() << "the camruler program is not built (" << CAMRULER_BINARY << ")";
  EXPECT_EQ(run("eval measure --dataset /nonexistent/folder").exit_code, 3);
  EXPECT_EQ(run("eval measure --dataset /tmp --generate 3").exit_code, 2);
  EXPECT_EQ(run("eval measure --generate 1 --kind narrow").exit_code, 2);
  EXPECT_EQ(run("eval measure").exit_code, 2);
}

}  // namespace
}  // namespace camruler
