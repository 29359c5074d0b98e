// Writers for `camruler measure` results beside JSON: CSV rows, SVG outlines at true scale (mm,
// for CAD and cutting) and the annotated photo. Strings and images only; the caller writes files.
#pragma once

#include "camruler/core/units.h"
#include "camruler/measure/measure_pipeline.h"

#include <opencv2/core.hpp>

#include <cstddef>
#include <string>

namespace camruler::io {

// With several photos, FILE.ext becomes FILE_<photo's stem>.ext; with one (or no path) it stays.
std::string output_path_for_image(const std::string& path, const std::string& image_name,
                                  size_t image_count);

std::string measure_csv_header();
// One row per object; `image_name` first so several images can share a file.
std::string measure_csv_rows(const measure::MeasureReport& report, LengthUnit unit,
                             const std::string& image_name);

// Outlines in the sheet frame, 1 SVG user unit = 1 mm, with the sheet's outline for reference.
std::string measure_svg(const measure::MeasureReport& report);

// The photo with the sheet outline, object outlines, min-area rectangle arrows and labels.
cv::Mat annotate_measurements(const cv::Mat& bgr, const measure::MeasureReport& report,
                              LengthUnit unit);

}  // namespace camruler::io
