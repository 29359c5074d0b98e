// plane_dev-format folders (an independent renderer's work-plane cells): NNNN.jpg, the empty
// cell NNNN_empty.jpg and the truth NNNN.json (schema synth-gt/1; the folder's README gives the
// format). Read for `camruler eval locate --dataset`.
#pragma once

#include "camruler/eval/locate_truth.h"
#include "camruler/plane/board_spec.h"
#include "camruler/plane/locate.h"

#include <opencv2/core.hpp>

#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace camruler::io {

// The truth files of the complete cells in `folder` (each with its two photos), sorted; or a
// sentence when the folder cannot be read or holds none.
std::variant<std::vector<std::filesystem::path>, std::string> list_locate_cells(
    const std::filesystem::path& folder);

// A cell's truth from its NNNN.json (only the objects labelled as boxes); a sentence when the
// file is unreadable or lacks a field.
std::variant<eval::LocateCellTruth, std::string> read_locate_cell_truth(
    const std::filesystem::path& truth_file);

// The cell's photos beside its truth file.
std::filesystem::path cell_photo_path(const std::filesystem::path& truth_file);
std::filesystem::path cell_empty_photo_path(const std::filesystem::path& truth_file);

// One cell located as a user would: calibrated on its empty photo (`plane calibrate`), then
// located against it (or on the board alone without `against_background`).
struct LocateCellOptions {
  plane::BoardFinder finder = plane::BoardFinder::kOpenCvSB;
  bool true_intrinsics = false;  // the renderer's camera matrix instead of the board's estimate
  bool against_background = true;
  plane::LocateOptions locate;
};

struct LocatedCell {
  eval::LocateCellTruth truth;
  cv::Mat photo;
  plane::PlaneCalibration calibration;
  plane::LocateReport report;
  std::vector<eval::TrueBox> true_boxes;  // the truth on the calibration's plane
};

// A sentence (as `eval locate` prints it after the cell's name) when the truth or a photo is
// unreadable or the board is not found in the empty photo.
std::variant<LocatedCell, std::string> locate_cell(const std::filesystem::path& truth_file,
                                                   const LocateCellOptions& options);

}  // namespace camruler::io
