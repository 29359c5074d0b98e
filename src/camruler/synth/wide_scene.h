// Scenes of every condition a one-photo measurement has to hold under, beyond random_scene's
// wood and cloth tables with dark objects: light tables (white desk, beige, speckled stone, light),
// coloured and dim light, glare, objects lying across a sheet edge or covering a corner,
// ID-card-style cards (coloured band, white strip, photo block), pale objects on white paper
// (white card, pale sticky note), boxes and standing or lying cylinders with cast shadows,
// touching objects of different colour and several coins of similar size.
//
//   RandomSceneOptions o;  // size, tilt range, lighting, distortion as for random_scene
//   SceneSpec spec = wide_scene(o, 42);  // a seed reproduces the scene
//
// The camera, sheet and lighting come from random_scene (its object options are ignored); the
// conditions are drawn from a second stream of the same seed, two to four items per scene.
#pragma once

#include "camruler/synth/scene.h"

#include <cstdint>

namespace camruler::synth {

// kSolid: one to three boxes, standing and lying cylinders of many sizes and colours on the
// sheet (with their cast shadows), nothing flat: for scoring three-dimensional measurement.
// kSheet: one condition that makes the sheet itself hard to find per scene
// (sheet_condition_scene.h).
enum class SceneKind { kDefault, kWide, kSolid, kSheet };
const char* scene_kind_name(SceneKind kind);
std::optional<SceneKind> parse_scene_kind(const std::string& name);

SceneSpec wide_scene(const RandomSceneOptions& options, uint64_t seed);
SceneSpec solid_scene(const RandomSceneOptions& options, uint64_t seed);

// random_scene, wide_scene, solid_scene or sheet_condition_scene.
SceneSpec scene_of_kind(SceneKind kind, const RandomSceneOptions& options, uint64_t seed);

}  // namespace camruler::synth
