// Readers of KITTI's object benchmark layout (image_2, image_3, calib, label_2): the labels of a
// frame (class, truncation, occlusion, left 2D box, 3D box h w l, location and yaw in the
// reference camera's frame) and the rectified projections P2 / P3, as the truth that
// eval/stereo_kitti_score.h scores against. DontCare regions are skipped.
#pragma once

#include "camruler/eval/stereo_kitti_score.h"

#include <optional>
#include <string>
#include <vector>

namespace camruler::io {

// The frame ids (file stems of label_2/*.txt), sorted; empty when DIR has no label_2 folder.
std::vector<std::string> kitti_frame_ids(const std::string& dir);

// DIR/SUB/ID.png or .jpg, whichever exists; empty when neither does.
std::string kitti_image_path(const std::string& dir, const std::string& sub, const std::string& id);

// The frame's calibration and labelled objects, their 3D boxes moved into camera 2's frame;
// nullopt with *why set when the calibration lacks P2 or P3 or a file cannot be read.
std::optional<eval::KittiFrameTruth> read_kitti_frame(const std::string& dir, const std::string& id,
                                                      std::string* why);

}  // namespace camruler::io
