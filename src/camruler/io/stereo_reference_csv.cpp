#include "camruler/io/stereo_reference_csv.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace camruler::io {

namespace {

// A reference set has a row per distance (about a dozen); far larger is not one.
constexpr std::uintmax_t kMaxCsvBytes = 16u << 20;

std::string fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

std::vector<std::string> header_names(const std::string& line) {
  std::vector<std::string> names;
  std::stringstream s(line);
  std::string name;
  while (std::getline(s, name, ','))
    names.push_back(name.substr(0, name.find_last_not_of(" \r") + 1));
  return names;
}

}  // namespace

std::variant<std::vector<stereo::ReferenceSample>, std::string> read_reference_csv(
    const std::string& path) {
  std::error_code ec;
  if (std::filesystem::file_size(path, ec) > kMaxCsvBytes && !ec)
    return path + " is too large for a reference CSV";
  std::ifstream in(path);
  if (!in) return "cannot read " + path;
  std::string line;
  if (!std::getline(in, line)) return path + " is empty";
  const std::vector<std::string> names = header_names(line);
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < names.size(); ++i) col[names[i]] = i;
  for (const char* n : {"distance_mm", "disparity_px", "box_width_px", "box_height_px",
                        "object_width_mm", "object_height_mm"})
    if (!col.count(n))
      return path + " lacks the column " + n + " (header: " + kStereoReferenceCsvHeader + ")";
  std::vector<stereo::ReferenceSample> samples;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \r") == std::string::npos) continue;
    std::vector<double> v;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) {
      try {
        v.push_back(std::stod(cell));
      } catch (...) {
        return path + ":" + std::to_string(number) + ": '" + cell + "' is not a number";
      }
    }
    if (v.size() < names.size()) return path + ":" + std::to_string(number) + ": too few columns";
    samples.push_back({v[col["distance_mm"]], v[col["disparity_px"]], v[col["box_width_px"]],
                       v[col["box_height_px"]], v[col["object_width_mm"]],
                       v[col["object_height_mm"]]});
  }
  return samples;
}

void write_reference_csv(std::ostream& out, const std::vector<stereo::ReferenceRecord>& records) {
  out << kStereoReferenceCsvHeader << "\n";
  for (const stereo::ReferenceRecord& r : records)
    out << fixed(r.sample.distance_mm, 1) << "," << fixed(r.sample.disparity_px, 4) << ","
        << fixed(r.sample.box_width_px, 2) << "," << fixed(r.sample.box_height_px, 2) << ","
        << r.sample.object_width_mm << "," << r.sample.object_height_mm << ","
        << fixed(r.disparity_paper_px, 2) << "," << fixed(r.match_score, 3) << "\n";
}

}  // namespace camruler::io
