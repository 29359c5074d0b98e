// Fuzz helper: the readers take a path, so each input is written to one file per process (the
// extension chooses OpenCV's YAML or XML parser, as for a user's file).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

inline std::string write_calibration_input(const uint8_t* data, size_t size) {
  const bool xml = size > 0 && data[0] == '<';
  const std::string path =
      "/tmp/camruler-fuzz-" + std::to_string(getpid()) + (xml ? ".xml" : ".yml");
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}
