// The reference CSV of `camruler stereo collect` / `stereo fit` (docs/STEREO.md): header
// kStereoReferenceCsvHeader, one row per known distance. Reading finds the columns by the
// header's names, so files with extra or reordered columns read too.
#pragma once

#include "camruler/stereo/reference_collection.h"

#include <ostream>
#include <string>
#include <variant>
#include <vector>

namespace camruler::io {

inline constexpr const char* kStereoReferenceCsvHeader =
    "distance_mm,disparity_px,box_width_px,box_height_px,object_width_mm,object_height_mm,"
    "disparity_paper_px,match_score";

// The samples, or one sentence saying which line or column is wrong.
std::variant<std::vector<stereo::ReferenceSample>, std::string> read_reference_csv(
    const std::string& path);

// The header and one row per record.
void write_reference_csv(std::ostream& out, const std::vector<stereo::ReferenceRecord>& records);

}  // namespace camruler::io
