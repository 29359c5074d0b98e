// MeasureReport to JSON, schema "camruler.measure/1" (documented in docs/MEASURE_JSON.md).
// `camruler measure --json`, the web API and the evaluation share it.
#pragma once

#include "camruler/core/units.h"
#include "camruler/measure/measure_pipeline.h"

#include <nlohmann/json.hpp>

#include <string>

namespace camruler::io {

inline constexpr const char* kMeasureSchema = "camruler.measure/1";

nlohmann::json measure_report_to_json(const measure::MeasureReport& report, LengthUnit unit,
                                      const std::string& image_name);

// A photo that could not be read: its name and the error ("unreadable_input" with the sentence).
nlohmann::json measure_unreadable_json(const std::string& image_name, const std::string& message);

// What --json writes: the one result itself, or {"schema", "results": [...]} for several.
nlohmann::json measure_batch_json(const nlohmann::json& results);

}  // namespace camruler::io
