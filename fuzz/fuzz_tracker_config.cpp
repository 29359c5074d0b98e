// The Ultralytics tracker YAML reader: any text gives a config or an error, never both or none.
#include "camruler/track/tracker_config.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto parse = camruler::track::parse_tracker_config(std::string(data, data + size));
  if (parse.config.has_value() == !parse.error.empty()) std::abort();
  return 0;
}
