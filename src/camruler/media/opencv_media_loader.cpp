#include "camruler/media/opencv_media_loader.h"

#include <dlfcn.h>

#include <filesystem>
#include <system_error>
#include <vector>

// Defined only when the plugin's source is compiled into the program itself.
extern "C" const camruler::media::OpenCvMedia* camruler_opencv_media_v1() __attribute__((weak));

namespace camruler::media {
namespace {

std::vector<std::filesystem::path> plugin_folders() {
  std::error_code ec;
  const std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const std::filesystem::path dir = program.parent_path();
  return {dir / "lib" / "camruler", dir.parent_path() / "lib" / "camruler"};
}

std::variant<const OpenCvMedia*, std::string> load_from_disk() {
  using Entry = const OpenCvMedia* (*)();
  std::string tried;
  for (const std::filesystem::path& folder : plugin_folders()) {
    const std::filesystem::path file = folder / kOpenCvMediaPlugin;
    tried += (tried.empty() ? "" : " and ") + folder.string();
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) continue;
    // Never closed: the plugin's code and OpenCV's state live until the process ends.
    void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle)
      return std::string("camruler's OpenCV media plugin ") + file.string() +
             " could not be loaded (" + dlerror() + "); rebuild or reinstall camruler";
    auto entry = reinterpret_cast<Entry>(dlsym(handle, "camruler_opencv_media_v1"));
    if (!entry)
      return std::string("camruler's OpenCV media plugin ") + file.string() +
             " is from another version of camruler; rebuild or reinstall camruler";
    return entry();
  }
  return std::string(
             "reading video, cameras and images other than JPEG needs camruler's "
             "OpenCV media plugin ") +
         kOpenCvMediaPlugin + ", which is not in " + (tried.empty() ? "any folder" : tried) +
         "; build it (cmake --build <build> --target camruler_opencv_media) or reinstall camruler";
}

}  // namespace

std::variant<const OpenCvMedia*, std::string> load_opencv_media() {
  static const std::variant<const OpenCvMedia*, std::string> loaded =
      camruler_opencv_media_v1
          ? std::variant<const OpenCvMedia*, std::string>(camruler_opencv_media_v1())
          : load_from_disk();
  return loaded;
}

const OpenCvMedia* opencv_media() {
  const auto loaded = load_opencv_media();
  const auto* media = std::get_if<const OpenCvMedia*>(&loaded);
  return media ? *media : nullptr;
}

std::string opencv_media_problem() {
  const auto loaded = load_opencv_media();
  const auto* reason = std::get_if<std::string>(&loaded);
  return reason ? *reason : std::string();
}

}  // namespace camruler::media
