# One test program per library module: tests/<module>/*.cpp -> camruler_<module>_tests.
include(GoogleTest)
file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  if(IS_DIRECTORY ${dir})
    get_filename_component(module ${dir} NAME)
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(sources AND (TARGET camruler_${module} OR module STREQUAL "cli"))
      add_executable(camruler_${module}_tests ${sources})
      set(deps)
      foreach(m core solid synth detect track measure stereo plane eval io server)
        if(TARGET camruler_${m})
          list(APPEND deps camruler::${m})
        endif()
      endforeach()
      target_link_libraries(camruler_${module}_tests PRIVATE ${deps} GTest::gtest GTest::gtest_main)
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
