#include "camruler/eval/locate_truth.h"

namespace camruler::eval {

std::vector<TrueBox> true_boxes_in_plane(const LocateCellTruth& cell,
                                         const plane::PlaneCalibration& calibration) {
  std::vector<TrueBox> boxes;
  const double sq = cell.board.square_mm;
  for (const CellBox& o : cell.boxes) {
    const cv::Point2d in_board = o.center_in_board_mm;
    const cv::Vec3d px = cell.image_from_board_mm * cv::Vec3d(in_board.x, in_board.y, 1);
    const cv::Vec3d q = calibration.plane_from_image * cv::Vec3d(px[0] / px[2], px[1] / px[2], 1);
    TrueBox b;
    b.center_mm = {q[0] / q[2], q[1] / q[2]};
    b.length_mm = o.length_mm, b.width_mm = o.width_mm, b.height_mm = o.height_mm;
    b.on_board = in_board.x > -sq && in_board.y > -sq && in_board.x < cell.board.inner_cols * sq &&
                 in_board.y < cell.board.inner_rows * sq;
    boxes.push_back(b);
  }
  return boxes;
}

std::vector<TrueBox> true_boxes_in_plane(const synth::WorkplaneSceneSpec& spec,
                                         const synth::WorkplaneScene& empty,
                                         const synth::WorkplaneScene& scene,
                                         const plane::PlaneCalibration& calibration,
                                         bool on_board) {
  const plane::BoardSpec board{spec.board_squares_x - 1, spec.board_squares_y - 1, spec.square_mm};
  const plane::BoardFrame frame = plane::board_frame_from_grid(
      empty.grid_corners_in_image, board, calibration.origin, calibration.x_clockwise);
  std::vector<TrueBox> boxes;
  for (const auto& t : scene.boxes) {
    const cv::Point2d world = t.box.center_in_board;
    const cv::Vec2d q = frame.plane_from_grid *
                        cv::Vec3d(world.x / spec.square_mm - 1, world.y / spec.square_mm - 1, 1);
    boxes.push_back({{q[0], q[1]}, t.box.length_mm, t.box.width_mm, t.box.height_mm, on_board});
  }
  return boxes;
}

}  // namespace camruler::eval
