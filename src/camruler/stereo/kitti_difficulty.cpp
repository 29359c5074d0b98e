#include "camruler/stereo/kitti_difficulty.h"

#include "camruler/core/enum_names.h"

namespace camruler::stereo {

namespace {

struct Limits {
  double min_height_px;
  int max_occluded;
  double max_truncated;
};

constexpr Limits kLimits[3] = {{40, 0, 0.15}, {25, 1, 0.30}, {25, 2, 0.50}};

}  // namespace

const char* kitti_difficulty_name(KittiDifficulty level) {
  switch (level) {
    case KittiDifficulty::kEasy:
      return "easy";
    case KittiDifficulty::kModerate:
      return "moderate";
    case KittiDifficulty::kHard:
      return "hard";
  }
  return "?";
}

std::optional<KittiDifficulty> parse_kitti_difficulty(std::string_view name) {
  constexpr KittiDifficulty kAll[] = {KittiDifficulty::kEasy, KittiDifficulty::kModerate,
                                      KittiDifficulty::kHard};
  return parse_by_name(name, kAll, kitti_difficulty_name);
}

bool in_kitti_difficulty(double box_height_px, int occluded, double truncated,
                         KittiDifficulty level) {
  const Limits& l = kLimits[int(level)];
  return box_height_px >= l.min_height_px && occluded >= 0 && occluded <= l.max_occluded &&
         truncated <= l.max_truncated;
}

std::optional<KittiDifficulty> kitti_difficulty(double box_height_px, int occluded,
                                                double truncated) {
  for (KittiDifficulty level :
       {KittiDifficulty::kEasy, KittiDifficulty::kModerate, KittiDifficulty::kHard})
    if (in_kitti_difficulty(box_height_px, occluded, truncated, level)) return level;
  return std::nullopt;
}

}  // namespace camruler::stereo
