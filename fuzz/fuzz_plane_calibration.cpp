// The work-plane calibration and camera intrinsics readers on arbitrary files.
#include "calibration_file.h"
#include "camruler/io/plane_calibration_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = write_calibration_input(data, size);
  (void)camruler::io::read_plane_calibration(path);
  (void)camruler::io::read_camera_intrinsics(path);
  return 0;
}
