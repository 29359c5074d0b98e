// The text table `camruler measure` prints for one photo: the reference and its confidence, one
// row per object (length, width, extents, diagonal, area, uncertainty and flags such as cut-off or
// a solid's shape and height) and the report's notes.
#pragma once

#include "camruler/core/units.h"
#include "camruler/measure/measure_pipeline.h"

#include <string>

namespace camruler::io {

std::string measure_table_text(const std::string& image_name, const measure::MeasureReport& report,
                               LengthUnit unit);

}  // namespace camruler::io
