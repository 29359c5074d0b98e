// The --reference and --units parsers: any text gives a valid reference (positive, finite
// sides) or a sentence saying what is accepted.
#include "camruler/core/reference_spec.h"
#include "camruler/core/units.h"

#include <cmath>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string error;
  auto spec = camruler::parse_reference_spec(text, &error);
  if (spec) {
    if (!(spec->short_mm > 0 && std::isfinite(spec->long_mm) && spec->long_mm >= spec->short_mm))
      std::abort();
  } else if (error.empty()) {
    std::abort();
  }
  (void)camruler::parse_length_unit(text);
  return 0;
}
