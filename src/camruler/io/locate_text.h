// The text `camruler locate` prints for a report: the note, the summary line (objects, finder,
// origin, pose, time) and one row per object with its naive, corrected, uniform-shift and cuboid
// centres and the cuboid's size, then each object's notes.
#pragma once

#include "camruler/plane/board_calibration.h"
#include "camruler/plane/locate.h"

#include <string>

namespace camruler::io {

std::string locate_report_text(const plane::LocateReport& report,
                               const plane::PlaneCalibration& calibration);

}  // namespace camruler::io
