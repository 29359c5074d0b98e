cmake_minimum_required(VERSION 3.25)
project(camruler VERSION 0.1.0 LANGUAGES CXX)

option(CAMRULER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CAMRULER_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(CAMRULER_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d dnn ml videoio video features2d)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

include(cmake/CamrulerModule.cmake)

# Library layers, dependencies pointing downward only (docs/ARCHITECTURE.md).
foreach(module core synth detect track measure stereo plane eval io server)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/camruler/${module}/CMakeLists.txt)
    add_subdirectory(src/camruler/${module})
  endif()
endforeach()

add_subdirectory(apps/camruler)

if(CAMRULER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(CAMRULER_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
