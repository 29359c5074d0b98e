// ONNX graph preparation on arbitrary bytes (a user's --model file), detect and segment, at the
// model's own size and at a given one; and the names literal of the export metadata.
#include "camruler/detect/yolo_graph.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> model(data, data + size);
  std::string error;
  (void)camruler::detect::prepare_yolo_graph(model, 0, 0, &error);
  (void)camruler::detect::prepare_yolo_graph(model, 320, 256, &error);
  (void)camruler::detect::prepare_yolo_segment_graph(model, 0, 0, &error);
  (void)camruler::detect::parse_names_literal(std::string(data, data + size));
  return 0;
}
