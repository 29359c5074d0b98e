# One test program per library layer: tests/<layer>/*.cpp -> camruler_<layer>_tests, linking its
# own layer and the layers its fixtures need (below), nothing else: an include of another layer
# fails the layer check (camruler_layer_check, scripts/check_layers.sh) and usually the link.
include(GoogleTest)

# Besides its own layer, what each test program uses: generated scenes (synth) and files (io).
# tests/cli runs the camruler program and builds its inputs with synth.
set(test_layers_cli synth)
set(test_layers_detect synth)
set(test_layers_eval synth plane)
set(test_layers_io synth)
set(test_layers_measure synth)
set(test_layers_plane io synth)
set(test_layers_server io plane synth)
set(test_layers_stereo io synth)
set(test_layers_synth io)
set(test_layers_track io synth)

file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  if(IS_DIRECTORY ${dir})
    get_filename_component(module ${dir} NAME)
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(sources AND (TARGET camruler_${module} OR module STREQUAL "cli"))
      add_executable(camruler_${module}_tests ${sources})
      set(deps)
      foreach(m ${module} ${test_layers_${module}})
        if(TARGET camruler_${m})
          list(APPEND deps camruler::${m})
        endif()
      endforeach()
      camruler_declare_layers(tests/${module} - ${deps})
      # The tests build their fixtures (images, videos) with OpenCV's own codecs; the libraries
      # do not link them (src/camruler/media).
      target_link_libraries(camruler_${module}_tests PRIVATE ${deps} opencv_imgcodecs
                            opencv_videoio GTest::gtest GTest::gtest_main)
      target_compile_definitions(camruler_${module}_tests PRIVATE
        CAMRULER_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
        CAMRULER_BINARY="$<TARGET_FILE:camruler>"
        CAMRULER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      camruler_compile_options(camruler_${module}_tests)
      gtest_discover_tests(camruler_${module}_tests DISCOVERY_TIMEOUT 60
        WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    endif()
  endif()
endforeach()

# Includes that point up or sideways fail here (the declarations come from every CMakeLists.txt,
# written at configure time).
add_test(NAME camruler_layer_check
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh
                 ${PROJECT_BINARY_DIR}/camruler_layers.txt ${PROJECT_SOURCE_DIR})
