// The text of `camruler eval locate`: one row per true box (its centres' errors, or "missed"),
// the spurious objects, and Table 3 summed over the scenes (locate_score.h).
#pragma once

#include "camruler/eval/locate_score.h"

#include <string>
#include <vector>

namespace camruler::eval {

std::string locate_row_header();

// Rows of one scene: "missed" rows always, the matched boxes' and spurious objects' rows only
// when not `quiet`.
std::string locate_scene_rows(const std::string& name, double tilt_deg,
                              const std::vector<TrueBox>& truths, const LocateSceneScore& score,
                              const plane::LocateReport& report, bool quiet);

// Table 3, the line on how the corrected centre's height was found (`height_from_edges`) and the
// anchor of the uniform shift, the cuboid's size errors and the counts.
std::string locate_table_text(const LocateTally& tally, bool height_from_edges,
                              const std::string& anchor);

}  // namespace camruler::eval
