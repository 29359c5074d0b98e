// A YOLO-format dataset as `camruler eval detect` reads it: a folder of images and a folder of
// label files, <image stem>.txt, one "class cx cy w h" per line in coordinates normalised to the
// image (a polygon line, as segment labels have, counts as its bounding box).
//
//   for (const auto& image : list_dataset_images("data/images")) {
//     auto labels = read_yolo_labels("data/labels/" + image.stem().string() + ".txt", size);
#pragma once

#include <opencv2/core.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace camruler::io {

// A label file holds a few lines per image; anything far larger is not one.
inline constexpr std::size_t kMaxLabelFileBytes = 16u << 20;

struct YoloLabel {
  int line = 0;  // 1-based, in its file
  int class_id = 0;
  cv::Rect2d box_in_image;  // image pixels
};

// `name` is used in messages ("labels/a.txt:3: expected ...").
std::variant<std::vector<YoloLabel>, std::string> parse_yolo_labels(const std::string& text,
                                                                    cv::Size image,
                                                                    const std::string& name);
// A missing file is an image without objects (no labels, no error).
std::variant<std::vector<YoloLabel>, std::string> read_yolo_labels(
    const std::filesystem::path& path, cv::Size image);

// The folder's images (.jpg, .jpeg, .png, .bmp, .tif, .tiff, .webp in any case), sorted by path.
std::vector<std::filesystem::path> list_dataset_images(const std::filesystem::path& folder);

}  // namespace camruler::io
