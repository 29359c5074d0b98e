// `camruler version`: prints the version and the OpenCV build in use.
#include "command.h"
#include "exit_codes.h"

#include <opencv2/core/version.hpp>

#include <iostream>

namespace camruler::app {
namespace {

RunFn setup_version(CLI::App&) {
  return [] {
    std::cout << "camruler " << CAMRULER_VERSION << " (OpenCV " << CV_VERSION << ")\n";
    return int(kExitOk);
  };
}

const bool registered =
    register_command({"version", "Print the version of camruler and of OpenCV", &setup_version});

}  // namespace
}  // namespace camruler::app
