// Opening a calibration or model file (YAML, XML or JSON) with OpenCV's FileStorage after the
// checks its parser does not make. OpenCV's YAML parser never returns on some malformed files
// (stray directives and document markers), and reads a file of any size whole; these files are a
// few kilobytes.
#pragma once

#include <opencv2/core.hpp>

#include <cstddef>
#include <string>

namespace camruler::io {

inline constexpr std::size_t kMaxCalibrationFileBytes = std::size_t(1) << 20;

// Reads `path` (at most kMaxCalibrationFileBytes), refuses text OpenCV's parser hangs on, and
// opens it in `fs` from memory. False when the file cannot be read, fails a check, or OpenCV
// refuses it (its exceptions are caught).
bool open_calibration_file(const std::string& path, cv::FileStorage& fs);

}  // namespace camruler::io
