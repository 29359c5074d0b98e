// MOT-challenge text files (motchallenge.net): one box per line, comma-separated,
//   frame, id, bb_left, bb_top, bb_width, bb_height, conf, x, y, z
// frame is 1-based; id is -1 in detection files. Ground-truth files of MOT16/17 use columns 7-9
// for (consider flag, class, visibility) instead. Whitespace around values is allowed and so is
// whitespace instead of commas; blank lines and lines starting with '#' are skipped.
//
//   auto read = camruler::io::read_mot_file("det.txt");
//   if (auto* error = std::get_if<camruler::io::MotReadError>(&read)) { /* error->message */ }
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace camruler::io {

struct MotRecord {
  int frame = 0;  // >= 1
  int id = -1;
  cv::Rect2d box_in_image;  // left, top, width, height in pixels
  double score = 1;         // column 7 (conf; the consider flag in MOT16/17 ground truth)
  std::array<double, 3> extra{-1, -1, -1};  // columns 8-10 (-1 where absent)
};

struct MotReadError {
  int line = 0;         // 1-based; 0 for file-level problems
  std::string message;  // "det.txt:12: column 5 (bb_width) is '-3', a width must not be negative."
};

// Parses the text of a MOT file; `name` is used in messages.
std::variant<std::vector<MotRecord>, MotReadError> parse_mot_text(const std::string& text,
                                                                  const std::string& name);
std::variant<std::vector<MotRecord>, MotReadError> read_mot_file(const std::string& path);

// One line per record: frame,id,left,top,width,height,score,x,y,z (2 decimals for boxes).
std::string format_mot(const std::vector<MotRecord>& records);
// nullopt on success, else one sentence.
std::optional<std::string> write_mot_file(const std::string& path,
                                          const std::vector<MotRecord>& records);

}  // namespace camruler::io
