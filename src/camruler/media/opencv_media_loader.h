// Finding and loading the OpenCV media plugin (opencv_media.h) on first use.
//
//   const auto media = media::load_opencv_media();
//   if (auto* reason = std::get_if<std::string>(&media)) ...   // one sentence for the user
//
// The plugin is looked for beside the running program: <dir>/lib/camruler (a build folder, where
// the program is <build>/camruler and the tests <build>/tests/...) and <dir>/../lib/camruler (an
// installation, bin/camruler and lib/camruler/). A program that compiles the plugin's source in
// (the fuzz harnesses) uses that copy and loads nothing.
#pragma once

#include "camruler/media/opencv_media.h"

#include <string>
#include <variant>

namespace camruler::media {

// The plugin's file name, for messages and the build.
inline constexpr const char* kOpenCvMediaPlugin = "libcamruler_opencv_media.so";

// Loaded once per process (thread-safe); later calls return the same answer.
std::variant<const OpenCvMedia*, std::string> load_opencv_media();

// The plugin, or nullptr when it cannot be loaded (opencv_media_problem() says why).
const OpenCvMedia* opencv_media();
// Empty when the plugin is loaded (loading it if nothing needed it yet); otherwise why it could
// not be, in one sentence.
std::string opencv_media_problem();

}  // namespace camruler::media
