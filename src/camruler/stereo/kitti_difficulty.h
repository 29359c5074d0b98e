// The KITTI object benchmark's difficulty levels (the devkit's evaluate_object.cpp: MIN_HEIGHT,
// MAX_OCCLUSION, MAX_TRUNCATION). They are cumulative: an easy object also counts as moderate
// and hard. Objects in none of them (truncated over 50%, box under 25 px high, occlusion 3) are
// not evaluated by KITTI's benchmark.
//
//   easy:     box height >= 40 px, occluded 0,  truncated <= 0.15
//   moderate: box height >= 25 px, occluded <= 1, truncated <= 0.30
//   hard:     box height >= 25 px, occluded <= 2, truncated <= 0.50
#pragma once

#include <optional>
#include <string_view>

namespace camruler::stereo {

enum class KittiDifficulty { kEasy = 0, kModerate = 1, kHard = 2 };
const char* kitti_difficulty_name(KittiDifficulty level);
std::optional<KittiDifficulty> parse_kitti_difficulty(
    std::string_view name);  // the inverse of kitti_difficulty_name

// Whether a labelled object (its 2D box height in pixels, the label's occluded 0-3 and truncated
// 0-1 fields) is evaluated at this level.
bool in_kitti_difficulty(double box_height_px, int occluded, double truncated,
                         KittiDifficulty level);

// The easiest level the object belongs to; nullopt when KITTI does not evaluate it.
std::optional<KittiDifficulty> kitti_difficulty(double box_height_px, int occluded,
                                                double truncated);

}  // namespace camruler::stereo
