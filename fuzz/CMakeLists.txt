# libFuzzer harnesses (clang only; scripts/fuzz.sh configures build-fuzz and runs them). Each
# harness compiles just the sources it exercises, instrumented for coverage with AddressSanitizer
# and UndefinedBehaviorSanitizer, so a fuzz build does not rebuild the whole library.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CAMRULER_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZ_CODECS REQUIRED IMPORTED_TARGET libjpeg libpng libwebp libtiff-4>=4.5 libexif)
# onnx_proto and protobuf come from src/camruler/detect (imported globally there).

set(src ${PROJECT_SOURCE_DIR}/src/camruler)
function(camruler_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp ${ARG_SOURCES})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(fuzz_${name} PRIVATE cxx_std_20)
  target_compile_options(fuzz_${name} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
                                              -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
endfunction()

# The OpenCV media plugin's source is compiled in (media/opencv_media_loader.h): the other
# formats are decoded in the harness itself, instrumented, instead of in a loaded plugin.
camruler_fuzzer(image_loader
  SOURCES ${src}/io/image_loader.cpp ${src}/io/image_admission.cpp ${src}/io/image_format.cpp
          ${src}/io/jpeg_decoder.cpp ${src}/io/exif_orientation.cpp
          ${src}/media/image_decoding.cpp ${src}/media/opencv_media_loader.cpp
          ${src}/media/plugin/opencv_media_plugin.cpp
  LIBS opencv_imgcodecs opencv_videoio opencv_core PkgConfig::FUZZ_CODECS ${CMAKE_DL_LIBS})
camruler_fuzzer(mot_reader SOURCES ${src}/io/mot_io.cpp LIBS opencv_core)
camruler_fuzzer(stereo_calibration
  SOURCES ${src}/io/stereo_calibration_io.cpp ${src}/io/file_storage_matrix.cpp
  ${src}/io/calibration_file.cpp LIBS opencv_core)
camruler_fuzzer(plane_calibration
  SOURCES ${src}/io/plane_calibration_io.cpp ${src}/io/file_storage_matrix.cpp ${src}/io/file_hash.cpp
  ${src}/io/calibration_file.cpp LIBS opencv_core)
camruler_fuzzer(yolo_graph SOURCES ${src}/detect/yolo_graph.cpp
  LIBS onnx_proto protobuf::libprotobuf opencv_core)
camruler_fuzzer(tracker_config SOURCES ${src}/track/tracker_config.cpp LIBS opencv_core yaml-cpp)
camruler_fuzzer(reference_spec SOURCES ${src}/core/reference_spec.cpp ${src}/core/units.cpp)

# The server's request handling (fuzz_server.cpp): the HTTP layer's sources, its own copy of the
# embedded web app, and the image loader as above; the measurement itself is stood in for.
pkg_check_modules(FUZZ_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)
set(server_src ${src}/server)
file(GLOB fuzz_web_files ${server_src}/web/*)
list(SORT fuzz_web_files)
set(fuzz_web_assets ${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cpp)
add_custom_command(
  OUTPUT ${fuzz_web_assets}
  COMMAND ${CMAKE_COMMAND} -DOUT=${fuzz_web_assets} "-DFILES=${fuzz_web_files}"
          -P ${server_src}/embed_web_assets.cmake
  DEPENDS ${fuzz_web_files} ${server_src}/embed_web_assets.cmake VERBATIM)
camruler_fuzzer(server
  SOURCES ${server_src}/web_server.cpp ${server_src}/http_edge.cpp ${server_src}/request_head.cpp
          ${server_src}/host_policy.cpp ${server_src}/log_escape.cpp
          ${server_src}/upload_checks.cpp ${server_src}/request_gate.cpp
          ${server_src}/web_assets.cpp ${fuzz_web_assets}
          ${src}/core/reference_spec.cpp ${src}/core/units.cpp
          ${src}/io/image_loader.cpp ${src}/io/image_admission.cpp ${src}/io/image_format.cpp
          ${src}/io/jpeg_decoder.cpp ${src}/io/exif_orientation.cpp
          ${src}/media/image_decoding.cpp ${src}/media/opencv_media_loader.cpp
          ${src}/media/plugin/opencv_media_plugin.cpp
  LIBS PkgConfig::FUZZ_HTTPLIB Threads::Threads opencv_imgcodecs opencv_videoio opencv_core
       PkgConfig::FUZZ_CODECS ${CMAKE_DL_LIBS})
target_compile_definitions(fuzz_server PRIVATE CAMRULER_VERSION="${PROJECT_VERSION}")
