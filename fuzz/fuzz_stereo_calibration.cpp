// The stereo and camera calibration readers (OpenCV FileStorage YAML/XML) on arbitrary files.
#include "calibration_file.h"
#include "camruler/io/stereo_calibration_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = write_calibration_input(data, size);
  (void)camruler::io::read_stereo_calibration(path);
  (void)camruler::io::read_camera_calibration(path);
  return 0;
}
