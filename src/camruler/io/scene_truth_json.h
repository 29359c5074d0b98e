// Ground truth of a synthetic scene (synth::SceneTruth) as JSON, the format of the
// scene_NNNN.truth.json files written by `camruler synth` (documented in docs/SYNTH.md).
//
//   nlohmann::json j = camruler::io::scene_truth_to_json(scene.truth);
//   std::string error;
//   auto truth = camruler::io::scene_truth_from_json(j, &error);  // nullopt + error on bad input
#pragma once

#include "camruler/synth/scene.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace camruler::io {

inline constexpr int kSceneTruthFormatVersion = 1;

nlohmann::json scene_truth_to_json(const synth::SceneTruth& truth);

// Reads what scene_truth_to_json wrote. Missing optional fields keep their defaults; a missing
// required field or a wrong type gives nullopt and, if `error` is given, a sentence.
std::optional<synth::SceneTruth> scene_truth_from_json(const nlohmann::json& j,
                                                       std::string* error = nullptr);

}  // namespace camruler::io
