// Image admission and decoding on arbitrary bytes: no crash, no undefined behaviour, and a
// decoded image is never larger than the admission allowed.
#include "camruler/io/image_admission.h"
#include "camruler/io/image_loader.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  camruler::io::LoadOptions options;
  // Small limits keep each run fast; the code paths are the same as at 200 MP.
  options.max_megapixels = 4;
  options.max_megapixels_other_formats = 2;
  options.reduce_above_megapixels = 1;
  auto loaded = camruler::io::decode_image_reduced(bytes, "fuzz", options);
  if (auto* image = std::get_if<camruler::io::LoadedImage>(&loaded)) {
    if (double(image->bgr.total()) > 4e6 || image->bgr.type() != CV_8UC3) std::abort();
    if (image->truncated == image->truncation_note.empty()) std::abort();
  }
  (void)camruler::io::read_image_header(bytes);
  return 0;
}
