// The MOT text reader: no crash on any text, and whatever it accepts survives a round trip
// through format_mot with the same number of records.
#include "camruler/io/mot_io.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto parsed = camruler::io::parse_mot_text(text, "fuzz.txt");
  if (auto* records = std::get_if<std::vector<camruler::io::MotRecord>>(&parsed)) {
    auto again = camruler::io::parse_mot_text(camruler::io::format_mot(*records), "again.txt");
    auto* reread = std::get_if<std::vector<camruler::io::MotRecord>>(&again);
    if (!reread || reread->size() != records->size()) std::abort();
  }
  return 0;
}
