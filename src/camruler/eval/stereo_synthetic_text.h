// The paper's tables on generated stereo scenes (eval/stereo_synthetic_evaluation.h) as text: the
// error per distance of each model and the mean accuracy of distance, width and height.
#pragma once

#include "camruler/eval/stereo_synthetic_evaluation.h"

#include <string>

namespace camruler::eval {

// The tables of one rig (calibrated or not) of `camruler eval stereo --synthetic`; a report
// that failed gives its reason.
std::string synthetic_stereo_text(const SyntheticStereoReport& report);

// `camruler eval stereo --synthetic`: both rigs (calibrated, then uncalibrated) evaluated with
// this seed and matching method, their titles and tables; *failed counts the rigs that failed.
std::string synthetic_stereo_tables(uint64_t seed, stereo::MatchMethod method, int* failed);

}  // namespace camruler::eval
