#include "camruler/eval/measure_evaluation.h"

#include "camruler/synth/scene.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

namespace camruler::eval {
namespace {

TEST(ForEachScene, RunsEveryIndexExactlyOnceWhateverTheWorkers) {
  for (int jobs : {1, 3, 20}) {
    std::vector<std::atomic<int>> runs(17);
    for_each_scene(17, jobs, [&](int i) { ++runs[i]; });
    for (int i = 0; i < 17; ++i) EXPECT_EQ(runs[i], 1) << "scene " << i << ", jobs " << jobs;
  }
}

TEST(ScoredScenesText, SkippedScenesAreListedInOrderAndLeftOutOfTheTally) {
  std::vector<ScoredScene> scenes(3);
  scenes[0].skipped = "a.json (no sheet in the truth)";
  scenes[2].skipped = "c.jpg (cannot open)";
  scenes[1].truth.name = "b.jpg";
  const ScoredText out = scored_scenes_text(scenes, "title", true);
  ASSERT_EQ(out.skipped.size(), 2u);
  EXPECT_EQ(out.skipped[0], "a.json (no sheet in the truth)");
  EXPECT_EQ(out.skipped[1], "c.jpg (cannot open)");
  EXPECT_EQ(out.text.rfind("\ntitle: per scene\n", 0), 0u) << out.text;
  EXPECT_NE(out.text.find("b.jpg"), std::string::npos) << out.text;
  EXPECT_EQ(out.text.find("a.json"), std::string::npos) << out.text;
}

// A generated top-down scene: both methods find the sheet, the plane method's report is scored
// against the truth and every flat object is matched within a millimetre.
TEST(EvaluateGeneratedScene, MeasuresBothMethodsAndScoresThePlaneReport) {
  synth::RandomSceneOptions options;
  options.width = 1200;
  options.height = 900;
  options.max_tilt_deg = 5;
  const auto scene = synth::render_scene(synth::random_scene(options, 11));
  const GeneratedSceneResult r = evaluate_generated_scene({scene.bgr, scene.truth, "seed 11"});
  ASSERT_TRUE(r.plane.ok()) << r.plane.message;
  ASSERT_TRUE(r.bbox.ok()) << r.bbox.message;
  EXPECT_EQ(r.plane.method, measure::MeasureMethod::kPlane);
  EXPECT_EQ(r.bbox.method, measure::MeasureMethod::kBbox);
  EXPECT_TRUE(r.scored.skipped.empty());
  EXPECT_EQ(r.scored.truth.name, "seed 11");
  EXPECT_TRUE(r.scored.reported.sheet_found);
  ASSERT_EQ(r.scored.score.objects.size(), scene.truth.objects.size());
  for (const ObjectScore& o : r.scored.score.objects) {
    if (!o.scored) continue;
    EXPECT_EQ(o.reports, 1);
    EXPECT_LT(o.error_mm, 1.0);
  }
  const ScoredText text =
      generated_tables_text({r, skipped_generated_scene("x.jpg (gone)")}, false, false);
  EXPECT_NE(text.text.find("Silhouette-matched summary (plane method)"), std::string::npos);
  ASSERT_EQ(text.skipped.size(), 1u);
  EXPECT_EQ(text.skipped[0], "x.jpg (gone)");
}

}  // namespace
}  // namespace camruler::eval
