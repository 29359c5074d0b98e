# The camruler program: main.cpp dispatches to subcommands; each cmd_*.cpp registers one
# (see command.h), so a new subcommand is a new file and nothing else changes.
file(GLOB cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(camruler ${cmd_sources})
set(app_deps)
foreach(module core media solid synth detect track measure stereo plane eval io server)
  if(TARGET camruler_${module})
    list(APPEND app_deps camruler::${module})
  endif()
endforeach()
target_link_libraries(camruler PRIVATE ${app_deps} CLI11::CLI11 Threads::Threads)
camruler_declare_layers(apps/camruler - ${app_deps})
camruler_compile_options(camruler)
target_compile_definitions(camruler PRIVATE CAMRULER_VERSION="${PROJECT_VERSION}")
set_target_properties(camruler PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# `cmake --install <build> --prefix DIR`: DIR/bin/camruler and DIR/lib/camruler/ (its plugin).
install(TARGETS camruler RUNTIME DESTINATION bin)
