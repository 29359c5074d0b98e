// LocateReport to JSON, schema "camruler.locate/1" (documented in docs/WORKPLANE.md).
// `camruler locate --json` and the web API's POST /api/locate share it.
#pragma once

#include "camruler/plane/board_calibration.h"
#include "camruler/plane/locate.h"

#include <nlohmann/json.hpp>

#include <string>

namespace camruler::io {

inline constexpr const char* kLocateSchema = "camruler.locate/1";

nlohmann::json locate_report_to_json(const plane::LocateReport& report,
                                     const plane::PlaneCalibration& calibration,
                                     const std::string& image_name);

// The calibration's summary (board, origin, homography, pose, and the kept empty-cell photo:
// background {image, image_size, hash} when there is one) as it appears in the report.
nlohmann::json plane_calibration_to_json(const plane::PlaneCalibration& calibration);

}  // namespace camruler::io
