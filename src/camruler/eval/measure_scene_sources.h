// Building the two sides of a scored scene (measure_scene.h) from the repository's own types:
// the generator's truth (synth::SceneTruth) and a measurement (measure::MeasureReport).
#pragma once

#include "camruler/eval/measure_scene.h"
#include "camruler/measure/measure_pipeline.h"
#include "camruler/synth/scene.h"

#include <string>

namespace camruler::eval {

// The first sheet's corners, every object with its silhouette and footprint; an object partly
// outside the image counts as truncated (the generator places objects without occlusion).
TrueScene true_scene_from_synth(const synth::SceneTruth& truth, const std::string& name);

// A report below its confidence gate or without a sheet counts as "not found", as the command
// line reports it.
ReportedScene reported_scene_from_measure(const measure::MeasureReport& report);

}  // namespace camruler::eval
