#include "camruler/eval/measure_evaluation.h"

#include "camruler/eval/measure_scene_sources.h"
#include "camruler/eval/measure_tally.h"
#include "camruler/eval/measure_tally_text.h"
#include "camruler/eval/method_tables.h"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <atomic>
#include <thread>

namespace camruler::eval {

void for_each_scene(int n, int jobs, const std::function<void(int)>& task) {
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i; (i = next++) < n;) task(i);
  };
  if (jobs > 1) cv::setNumThreads(1);  // parallel over scenes instead of inside each
  std::vector<std::thread> threads;
  for (int t = 1; t < std::min(jobs, n); ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
}

ScoredText scored_scenes_text(const std::vector<ScoredScene>& scenes, const std::string& title,
                              bool per_scene) {
  ScoredText out;
  GroupedTally tally;
  if (per_scene) out.text += "\n" + title + ": per scene\n";
  for (const ScoredScene& s : scenes) {
    if (!s.skipped.empty()) {
      out.skipped.push_back(s.skipped);
      continue;
    }
    tally.add(s.truth, s.score);
    if (per_scene) out.text += scene_score_text(s.truth, s.reported, s.score);
  }
  out.text += tally_summary_text(tally, title);
  return out;
}

GeneratedSceneResult evaluate_generated_scene(const GeneratedScene& scene) {
  GeneratedSceneResult r;
  r.truth = scene.truth;
  measure::MeasureOptions options;
  options.method = measure::MeasureMethod::kPlane;
  r.plane = measure::measure_image(scene.bgr, options);
  options.method = measure::MeasureMethod::kBbox;
  r.bbox = measure::measure_image(scene.bgr, options);
  r.scored.truth = true_scene_from_synth(scene.truth, scene.name);
  r.scored.reported = reported_scene_from_measure(r.plane);
  r.scored.score = score_scene(r.scored.truth, r.scored.reported);
  return r;
}

GeneratedSceneResult skipped_generated_scene(const std::string& why) {
  GeneratedSceneResult r;
  r.scored.skipped = why;
  return r;
}

ScoredText generated_tables_text(const std::vector<GeneratedSceneResult>& results, bool verbose,
                                 bool per_scene) {
  MethodTables tables;
  int measured = 0;
  std::string verbose_lines;
  std::vector<ScoredScene> scenes;
  for (const GeneratedSceneResult& r : results) {
    scenes.push_back(r.scored);
    if (!r.scored.skipped.empty()) continue;
    ++measured;
    const std::string lines = tables.add(r.plane, r.bbox, r.truth);
    if (verbose) verbose_lines += lines;
  }
  ScoredText out =
      scored_scenes_text(scenes, "Silhouette-matched summary (plane method)", per_scene);
  out.text = verbose_lines + tables.text(measured) + out.text;
  return out;
}

}  // namespace camruler::eval
