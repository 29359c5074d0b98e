#include "camruler/io/kitti_object.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace camruler::io {

namespace {

namespace fs = std::filesystem;

// A label or calibration file is a few kilobytes; anything far larger is not one.
constexpr std::uintmax_t kMaxKittiFileBytes = 4u << 20;

bool small_file(const fs::path& path) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  return !ec && size <= kMaxKittiFileBytes;
}

// P2 and P3 (3x4) of a KITTI calibration file.
bool read_projections(const fs::path& path, cv::Matx34d& p2, cv::Matx34d& p3) {
  if (!small_file(path)) return false;
  std::ifstream in(path);
  std::string line;
  int found = 0;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string key;
    s >> key;
    cv::Matx34d* target = key == "P2:" ? &p2 : key == "P3:" ? &p3 : nullptr;
    if (!target) continue;
    for (int i = 0; i < 12; ++i) s >> (*target)(i / 4, i % 4);
    found += bool(s);
  }
  return found == 2;
}

// P2 = K [I | t] with t = K^-1 P2(:, 3): a label's reference-camera location plus t is in
// camera 2's frame (rectified: same axes).
cv::Vec3d camera2_from_reference(const cv::Matx34d& p2) {
  const double tz = p2(2, 3);
  return {(p2(0, 3) - p2(0, 2) * tz) / p2(0, 0), (p2(1, 3) - p2(1, 2) * tz) / p2(1, 1), tz};
}

std::vector<eval::KittiObjectTruth> read_labels(const fs::path& path, const cv::Vec3d& t) {
  std::vector<eval::KittiObjectTruth> objects;
  if (!small_file(path)) return objects;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    eval::KittiObjectTruth o;
    double alpha, x1, y1, x2, y2, h, w, l, ry;
    cv::Vec3d location;
    if (!(s >> o.type >> o.truncated >> o.occluded >> alpha >> x1 >> y1 >> x2 >> y2 >> h >> w >>
          l >> location[0] >> location[1] >> location[2] >> ry))
      continue;
    if (o.type == "DontCare") continue;
    o.box_in_left = cv::Rect2d(x1, y1, x2 - x1, y2 - y1);
    o.box_in_camera = {location + t, h, w, l, ry};
    objects.push_back(o);
  }
  return objects;
}

}  // namespace

std::vector<std::string> kitti_frame_ids(const std::string& dir) {
  std::vector<std::string> ids;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "label_2", ec))
    if (e.path().extension() == ".txt") ids.push_back(e.path().stem().string());
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::string kitti_image_path(const std::string& dir, const std::string& sub,
                             const std::string& id) {
  for (const char* ext : {".png", ".jpg"}) {
    const fs::path p = fs::path(dir) / sub / (id + ext);
    if (fs::exists(p)) return p.string();
  }
  return {};
}

std::optional<eval::KittiFrameTruth> read_kitti_frame(const std::string& dir, const std::string& id,
                                                      std::string* why) {
  eval::KittiFrameTruth frame;
  frame.id = id;
  if (!read_projections(fs::path(dir) / "calib" / (id + ".txt"), frame.p2, frame.p3)) {
    *why = "calib lacks P2/P3";
    return std::nullopt;
  }
  frame.objects =
      read_labels(fs::path(dir) / "label_2" / (id + ".txt"), camera2_from_reference(frame.p2));
  return frame;
}

}  // namespace camruler::io
