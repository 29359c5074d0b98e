# camruler_module(NAME DEPS dep...): a static library from src/camruler/NAME/*.cpp, target
# camruler_NAME, alias camruler::NAME. Each module folder's CMakeLists.txt calls this once. DEPS
# are the layer's real dependencies: the camruler::<layer> ones are all the layers its files may
# include (the layer check holds them to it), the others the libraries it links.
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

# Declares what a folder's code may include for the layer check (scripts/check_layers.sh, run by
# ctest): FOLDER relative to the source root, LAYER its own layer name (or - for a program), then
# what it links; the camruler::<layer> entries among them are its declared layers.
function(camruler_declare_layers folder layer)
  set(names)
  foreach(dep ${ARGN})
    if(dep MATCHES "^camruler::(.+)$")
      list(APPEND names ${CMAKE_MATCH_1})
    endif()
  endforeach()
  list(JOIN names " " joined)
  set_property(GLOBAL APPEND PROPERTY CAMRULER_LAYER_LINES "${folder} ${layer} ${joined}")
endfunction()

# Writes the declarations to <build>/camruler_layers.txt, the layer check's input; called once,
# after every folder has declared its layers.
function(camruler_write_layer_declarations)
  get_property(lines GLOBAL PROPERTY CAMRULER_LAYER_LINES)
  list(JOIN lines "\n" text)
  file(WRITE ${PROJECT_BINARY_DIR}/camruler_layers.txt "${text}\n")
endfunction()

function(camruler_module name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  camruler_declare_layers(${folder} ${name} ${ARG_DEPS})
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
