camruler_module(io DEPS camruler::core opencv_imgcodecs nlohmann_json::nlohmann_json)
target_compile_definitions(camruler_io PUBLIC CAMRULER_VERSION="${PROJECT_VERSION}")
