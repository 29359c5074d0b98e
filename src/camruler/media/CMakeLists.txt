# media: images and video in and out of memory without linking OpenCV's imgcodecs and videoio.
# JPEG and PNG are encoded by libjpeg and libpng here, PNG and WebP decoded by libpng and libwebp
# (JPEG decoding with its reduced sizes is io's, by libjpeg); everything else (video, cameras, other
# formats, decoding outside io's photo path) is OpenCV's, in the plugin built below and loaded
# on first use (opencv_media.h). Linking those two libraries into the program costs about 0.3 s
# at every start (GStreamer, FFmpeg, GDAL, HDF5: some 230 shared libraries).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MEDIA_CODECS REQUIRED IMPORTED_TARGET libjpeg libpng libwebp zlib)
camruler_module(media DEPS opencv_core PkgConfig::MEDIA_CODECS ${CMAKE_DL_LIBS})

# The plugin: a shared object beside the programs (<build>/lib/camruler, and lib/camruler in an
# installation), found from the running program's own path (opencv_media_loader.h).
add_library(camruler_opencv_media MODULE plugin/opencv_media_plugin.cpp)
target_include_directories(camruler_opencv_media PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(camruler_opencv_media PRIVATE opencv_core opencv_imgcodecs opencv_videoio)
camruler_compile_options(camruler_opencv_media)
set_target_properties(camruler_opencv_media PROPERTIES
  PREFIX "lib" OUTPUT_NAME camruler_opencv_media
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/camruler
  CXX_VISIBILITY_PRESET hidden)
# Whatever uses media needs the plugin built beside it.
add_dependencies(camruler_media camruler_opencv_media)
install(TARGETS camruler_opencv_media LIBRARY DESTINATION lib/camruler)
