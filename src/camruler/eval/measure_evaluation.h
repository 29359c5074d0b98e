// The runs behind `camruler eval measure`: scenes measured in parallel and kept in their order (so
// the figures do not depend on the number of workers), each scene scored against its truth, and
// the text of the tables. Generated scenes are measured with the plane and the bbox method (the
// paper-style tables compare them); every scored scene feeds the silhouette-matched summary.
//
//   std::vector<GeneratedSceneResult> results(n);
//   for_each_scene(n, jobs, [&](int i) { results[i] = evaluate_generated_scene(render(i)); });
//   std::fputs(generated_tables_text(results, verbose).c_str(), stdout);
#pragma once

#include "camruler/eval/measure_scene.h"
#include "camruler/eval/measure_score.h"
#include "camruler/measure/measure_pipeline.h"
#include "camruler/synth/scene.h"

#include <opencv2/core.hpp>

#include <functional>
#include <string>
#include <vector>

namespace camruler::eval {

// Runs task(i) for i in [0, n) on `jobs` threads; each task writes only its own slot.
void for_each_scene(int n, int jobs, const std::function<void(int)>& task);

struct ScoredScene {
  TrueScene truth;
  ReportedScene reported;
  SceneScore score;
  std::string skipped;  // why the scene could not be scored (unreadable truth or image)
};

// The silhouette-matched summary of `scenes` under `title`, after one block per scene when
// `per_scene`; the skipped scenes' reasons in `skipped` (in scene order).
struct ScoredText {
  std::string text;
  std::vector<std::string> skipped;
};
ScoredText scored_scenes_text(const std::vector<ScoredScene>& scenes, const std::string& title,
                              bool per_scene);

// A generated scene: the photo, its truth and the name it is listed under.
struct GeneratedScene {
  cv::Mat bgr;
  synth::SceneTruth truth;
  std::string name;
};

struct GeneratedSceneResult {
  synth::SceneTruth truth;
  measure::MeasureReport plane, bbox;  // the same photo measured with each method
  ScoredScene scored;                  // the plane method's report against the truth
};

// `scene` measured with both methods (default options otherwise) and scored.
GeneratedSceneResult evaluate_generated_scene(const GeneratedScene& scene);

// A scene that could not be read: it is skipped in every table.
GeneratedSceneResult skipped_generated_scene(const std::string& why);

// The paper-style tables (with every matched object when `verbose`) then the silhouette-matched
// summary of the plane method; the skipped scenes' reasons in `skipped`.
ScoredText generated_tables_text(const std::vector<GeneratedSceneResult>& results, bool verbose,
                                 bool per_scene);

}  // namespace camruler::eval
