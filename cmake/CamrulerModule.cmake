# camruler_module(NAME DEPS dep...): a static library from src/camruler/NAME/*.cpp, target
# camruler_NAME, alias camruler::NAME. Each module folder's CMakeLists.txt calls this once.
function(camruler_compile_options target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CAMRULER_SANITIZE)
    # Non-recoverable: an undefined-behaviour report ends the program, so the test that caused
    # it fails instead of printing a line nobody reads.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined
                                             -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined -fno-sanitize-recover=all)
  endif()
endfunction()

function(camruler_module name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT sources)
    # A layer with headers only (so far): an interface library keeps dependents building.
    add_library(camruler_${name} INTERFACE)
    add_library(camruler::${name} ALIAS camruler_${name})
    target_include_directories(camruler_${name} INTERFACE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(camruler_${name} INTERFACE ${ARG_DEPS})
    return()
  endif()
  add_library(camruler_${name} STATIC ${sources})
  add_library(camruler::${name} ALIAS camruler_${name})
  target_include_directories(camruler_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(camruler_${name} PUBLIC ${ARG_DEPS})
  camruler_compile_options(camruler_${name})
endfunction()
