// Scenes of the conditions under which the reference sheet itself is hard to find, one condition
// per scene, on the tables of the wide scenes (light, textured and dark):
// - kShadowOverSide: a tall box on the sheet casts its shadow across a side of the sheet, so that
//   along part of that side the paper lies in shadow and the table beyond it may not;
// - kTallObjectsOverCorners: two tall cans stand at the two sheet corners farthest from the
//   camera and hide them (with an oblique camera, 40-50 degrees, as a user photographs cans);
// - kObjectOverCornerAndSide: a large flat object covers one corner and most of a side;
// - kHighIsoGrain: a grainy photo (sensor noise of 10-18 grey levels, as a phone's high ISO in
//   dim light) with the ordinary scene's objects.
//
//   RandomSceneOptions o;  // size, tilt range, lighting, distortion as for random_scene
//   SceneSpec spec = sheet_condition_scene(SheetCondition::kShadowOverSide, o, 42);
//
// The camera and sheet come from random_scene; the condition is drawn from a second stream of the
// same seed.
#pragma once

#include "camruler/synth/scene.h"

#include <cstdint>

namespace camruler::synth {

enum class SheetCondition {
  kShadowOverSide,
  kTallObjectsOverCorners,
  kObjectOverCornerAndSide,
  kHighIsoGrain
};
inline constexpr int kSheetConditionCount = 4;
const char* sheet_condition_name(SheetCondition condition);

SceneSpec sheet_condition_scene(SheetCondition condition, const RandomSceneOptions& options,
                                uint64_t seed);

// One of the conditions, drawn from the seed.
SceneSpec sheet_condition_scene(const RandomSceneOptions& options, uint64_t seed);

}  // namespace camruler::synth
