// The text of `camruler eval measure`'s tables: the summary of a GroupedTally (sheets found and
// wrong, flat and 3D objects, split and spurious) with one row per table texture, lighting and
// tilt band, and one line per scene. Pure formatting: the command prints the strings.
#pragma once

#include "camruler/eval/measure_scene.h"
#include "camruler/eval/measure_score.h"
#include "camruler/eval/measure_tally.h"

#include <string>

namespace camruler::eval {

// `title` heads the block, e.g. the data set's folder.
std::string tally_summary_text(const GroupedTally& tally, const std::string& title);

// Two lines: scene, texture, lighting, tilt, sheet outcome; then each true object as
// "shape[3D] LxW -> lxw (reports)" or "MISSING" ("not scored" when truncated or hidden).
std::string scene_score_text(const TrueScene& truth, const ReportedScene& reported,
                             const SceneScore& score);

}  // namespace camruler::eval
