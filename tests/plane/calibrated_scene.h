// A generated work-plane scene rendered with and without its boxes, the plane calibrated on the
// empty one (as a robot cell is calibrated once): the fixture of the locate tests.
#pragma once

#include "camruler/plane/board_calibration.h"
#include "camruler/synth/workplane_scene.h"

#include <gtest/gtest.h>

namespace camruler::plane {

struct Calibrated {
  synth::WorkplaneSceneSpec spec;
  synth::WorkplaneScene empty, scene;
  PlaneCalibration cal;
};

// Renders the scene with and without its boxes and calibrates the plane on the empty one.
inline Calibrated calibrated_scene(synth::WorkplaneSceneSpec spec, bool give_intrinsics) {
  Calibrated c;
  c.spec = std::move(spec);
  c.empty = synth::render_workplane(c.spec, false);
  c.scene = synth::render_workplane(c.spec, true);
  BoardCalibrationOptions options;
  if (give_intrinsics)
    options.intrinsics = CameraIntrinsics{c.empty.intrinsics, {}, c.empty.bgr.size()};
  const BoardSpec board{c.spec.board_squares_x - 1, c.spec.board_squares_y - 1, c.spec.square_mm};
  auto report = calibrate_board(c.empty.bgr, board, options);
  EXPECT_TRUE(report.calibration) << report.reason;
  if (report.calibration) c.cal = *report.calibration;
  return c;
}

inline Calibrated make(uint64_t seed, bool give_intrinsics, synth::RandomWorkplaneOptions o = {}) {
  return calibrated_scene(synth::random_workplane_scene(o, seed), give_intrinsics);
}

}  // namespace camruler::plane
