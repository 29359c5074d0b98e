# The I/O edge: files and formats for the layers below it. Its real dependencies: the ground-truth
# readers (synth, eval), measure_photo (measure), the calibration and model files (stereo, plane).
set(io_deps camruler::core camruler::media camruler::synth camruler::measure camruler::stereo
            camruler::plane camruler::eval opencv_imgproc nlohmann_json::nlohmann_json)
# libexif (Debian's libexif-dev) reads the focal length from photos; no CMake package, so pkg-config.
# The image codecs (libjpeg62-turbo-dev, libpng-dev, libwebp-dev, libtiff-dev) are the libraries
# OpenCV decodes with: image admission reads each header with the decoder's own code.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBEXIF REQUIRED IMPORTED_TARGET libexif)
pkg_check_modules(IMAGE_CODECS REQUIRED IMPORTED_TARGET libjpeg libpng libwebp libtiff-4>=4.5)
list(APPEND io_deps PkgConfig::LIBEXIF PkgConfig::IMAGE_CODECS)
camruler_module(io DEPS ${io_deps})
target_compile_definitions(camruler_io PUBLIC CAMRULER_VERSION="${PROJECT_VERSION}")
