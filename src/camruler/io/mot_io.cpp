#include "camruler/io/mot_io.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace camruler::io {

namespace {

const char* const kColumnNames[10] = {"frame",     "id",   "bb_left", "bb_top", "bb_width",
                                      "bb_height", "conf", "x",       "y",      "z"};

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string current;
  bool any = false;
  auto flush = [&] {
    fields.push_back(current);
    current.clear();
  };
  const bool has_comma = line.find(',') != std::string::npos;
  for (char ch : line) {
    if (has_comma ? ch == ',' : (ch == ' ' || ch == '\t')) {
      if (has_comma || !current.empty()) flush();
      any = true;
      continue;
    }
    if (ch == ' ' || ch == '\t') continue;
    current += ch;
    any = true;
  }
  if (any && (has_comma || !current.empty())) flush();
  return fields;
}

}  // namespace

std::variant<std::vector<MotRecord>, MotReadError> parse_mot_text(const std::string& text,
                                                                  const std::string& name) {
  std::vector<MotRecord> records;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  auto error = [&](const std::string& what) {
    return MotReadError{line_no, name + ":" + std::to_string(line_no) + ": " + what};
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find('\0') != std::string::npos)
      return error("contains a NUL byte; this is not a MOT text file.");
    size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> fields = split_fields(line);
    if (fields.size() < 6)
      return error("has " + std::to_string(fields.size()) +
                   " columns; a MOT line needs at least 6 (frame,id,bb_left,bb_top,bb_width,"
                   "bb_height).");
    if (fields.size() > 10)
      return error("has " + std::to_string(fields.size()) + " columns; at most 10 are allowed.");
    double v[10] = {0, 0, 0, 0, 0, 0, 1, -1, -1, -1};
    for (size_t c = 0; c < fields.size(); ++c) {
      const std::string& f = fields[c];
      const std::string col = "column " + std::to_string(c + 1) + " (" + kColumnNames[c] + ")";
      if (f.empty()) return error(col + " is empty.");
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(f.c_str(), &end);
      if (end == f.c_str() || *end != '\0') return error(col + " is '" + f + "', not a number.");
      if (errno == ERANGE || !std::isfinite(x))
        return error(col + " is '" + f + "', not a finite number.");
      v[c] = x;
    }
    if (v[0] != std::floor(v[0]) || v[0] < 1 || v[0] > 1e9)
      return error("column 1 (frame) is '" + fields[0] + "'; frames are integers from 1.");
    if (v[1] != std::floor(v[1]) || std::fabs(v[1]) > 2e9)
      return error("column 2 (id) is '" + fields[1] + "'; an id is an integer (-1 for none).");
    if (v[4] < 0) return error("column 5 (bb_width) is '" + fields[4] + "'; must not be negative.");
    if (v[5] < 0)
      return error("column 6 (bb_height) is '" + fields[5] + "'; must not be negative.");
    MotRecord r;
    r.frame = int(v[0]);
    r.id = int(v[1]);
    r.box_in_image = {v[2], v[3], v[4], v[5]};
    r.score = v[6];
    r.extra = {v[7], v[8], v[9]};
    records.push_back(r);
  }
  return records;
}

std::variant<std::vector<MotRecord>, MotReadError> read_mot_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return MotReadError{0, path + ": cannot be opened (missing or unreadable)."};
  std::ostringstream buffer;
  buffer << file.rdbuf();
  if (file.bad()) return MotReadError{0, path + ": could not be read."};
  return parse_mot_text(buffer.str(), path);
}

std::string format_mot(const std::vector<MotRecord>& records) {
  std::string out;
  // Wide enough for %.2f of the largest finite double (309 digits) in all four box fields.
  char line[1600];
  for (const MotRecord& r : records) {
    std::snprintf(line, sizeof line, "%d,%d,%.2f,%.2f,%.2f,%.2f,%.4g,%g,%g,%g\n", r.frame, r.id,
                  r.box_in_image.x, r.box_in_image.y, r.box_in_image.width, r.box_in_image.height,
                  r.score, r.extra[0], r.extra[1], r.extra[2]);
    out += line;
  }
  return out;
}

std::optional<std::string> write_mot_file(const std::string& path,
                                          const std::vector<MotRecord>& records) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) return "cannot write " + path + " (check the folder exists and is writable).";
  file << format_mot(records);
  file.close();
  if (!file) return "writing " + path + " failed (disk full?).";
  return std::nullopt;
}

}  // namespace camruler::io
