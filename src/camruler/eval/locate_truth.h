// True boxes of `camruler eval locate`'s scenes in camruler's plane frame, whichever made them:
// the work-plane generator (synth/workplane_scene.h) or a plane_dev-format cell of another
// renderer (its truth read by io/locate_dataset.h). Pure: truth and a calibration in, boxes out.
#pragma once

#include "camruler/eval/locate_score.h"
#include "camruler/plane/board_calibration.h"
#include "camruler/synth/workplane_scene.h"

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler::eval {

// One box of a cell's truth, in the renderer's board frame (origin at inner corner (0,0)).
struct CellBox {
  cv::Point2d center_in_board_mm;  // the footprint's centre
  double length_mm = 0, width_mm = 0, height_mm = 0;
};

// A plane_dev cell's truth (synth-gt/1): the board, the board's homography into the photo and
// the renderer's camera.
struct LocateCellTruth {
  plane::BoardSpec board;
  cv::Matx33d image_from_board_mm;  // undistorted pixels from board mm
  cv::Matx33d camera_matrix;
  std::vector<double> distortion;
  double tilt_deg = 0;
  std::vector<CellBox> boxes;
};

// The cell's boxes on `calibration`'s plane, compared through the image: each true footprint
// centre goes through the truth's homography into the photo and through the calibration onto
// camruler's plane. On the board when on its squares (one square beyond the inner corners).
std::vector<TrueBox> true_boxes_in_plane(const LocateCellTruth& cell,
                                         const plane::PlaneCalibration& calibration);

// A generated scene's boxes in the frame `calibration` chose from the board's corners.
std::vector<TrueBox> true_boxes_in_plane(const synth::WorkplaneSceneSpec& spec,
                                         const synth::WorkplaneScene& empty,
                                         const synth::WorkplaneScene& scene,
                                         const plane::PlaneCalibration& calibration, bool on_board);

}  // namespace camruler::eval
