// The scenes `camruler eval measure` reads from folders: a synth-gt/1 data set (NNNN.jpg beside
// NNNN.json, an independent renderer's format) scored the way `camruler measure PHOTO` measures
// with its defaults, and a folder written by `camruler synth` (scene_NNNN.jpg beside
// scene_NNNN.truth.json).
#pragma once

#include "camruler/eval/measure_evaluation.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace camruler::io {

// The NNNN.json files of a synth-gt/1 folder, sorted (index.json and the like left out).
std::vector<std::filesystem::path> synth_gt_truth_files(const std::string& dir);

// The scene of one NNNN.json: its photo measured through measure_photo_file() with default
// options and scored; `skipped` says why when the truth or the photo cannot be read.
eval::ScoredScene score_synth_gt_scene(const std::filesystem::path& truth_file);

// The scene_*.jpg photos of a `camruler synth` folder (annotated copies left out), sorted.
std::vector<std::string> synth_scene_images(const std::string& dir);

// The photo and its truth (scene_NNNN.truth.json); nullopt when either cannot be read.
std::optional<eval::GeneratedScene> load_synth_scene(const std::string& image_path);

}  // namespace camruler::io
