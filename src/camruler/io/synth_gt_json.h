// Ground truth of the independent renderer's scenes (schema "synth-gt/1", the NNNN.json files of
// ../shared/data/mono_dev) as an eval::TrueScene: the image name, the sheet's corners in image
// pixels, and per object its visible silhouette, its measurable footprint (length, width), height,
// truncation and visible share; the table texture, lighting condition and camera tilt.
//
//   std::string error;
//   auto scene = camruler::io::true_scene_from_synth_gt(nlohmann::json::parse(text), &error);
#pragma once

#include "camruler/eval/measure_scene.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace camruler::io {

inline constexpr const char* kSynthGtSchema = "synth-gt/1";

// nullopt and, if `error` is given, a sentence when the document is not synth-gt/1 or lacks a
// required field (image, sheet.corners_px, objects with silhouette_px, measurable, dims_mm).
std::optional<eval::TrueScene> true_scene_from_synth_gt(const nlohmann::json& j,
                                                        std::string* error = nullptr);

}  // namespace camruler::io
