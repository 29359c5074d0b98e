# The I/O edge may use every layer below it (whichever exist).
set(io_deps camruler::core opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json)
foreach(layer synth detect track measure stereo plane)
  if(TARGET camruler_${layer})
    list(APPEND io_deps camruler::${layer})
  endif()
endforeach()
# libexif (Debian's libexif-dev) reads the focal length from photos; no CMake package, so pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBEXIF REQUIRED IMPORTED_TARGET libexif)
list(APPEND io_deps PkgConfig::LIBEXIF)
camruler_module(io DEPS ${io_deps})
target_compile_definitions(camruler_io PUBLIC CAMRULER_VERSION="${PROJECT_VERSION}")
