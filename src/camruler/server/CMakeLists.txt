# The HTTP server and web app of `camruler serve` (docs/WEB_API.md, docs/WEB_APP.md).
# cpp-httplib comes from Debian as a compiled library: take its flags from pkg-config, because the
# classes' layout depends on the features (OpenSSL, zlib, brotli) the library was built with.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

camruler_module(server DEPS camruler::io camruler::measure camruler::plane PkgConfig::CPPHTTPLIB
                        Threads::Threads)

# The web app's files are compiled into the library (web_assets_data.cpp, generated at build time
# from web/), so the server never reads a path on disk and editing a file rebuilds the table.
file(GLOB web_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
list(SORT web_files)
set(web_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cpp)
add_custom_command(
  OUTPUT ${web_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${web_assets_cpp} "-DFILES=${web_files}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake
  DEPENDS ${web_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake
  COMMENT "Embedding the web app (${CMAKE_CURRENT_SOURCE_DIR}/web)"
  VERBATIM)
target_sources(camruler_server PRIVATE ${web_assets_cpp})

# Browser test of the web app in headless Chromium (web-tests/). It needs node, Debian's chromium
# and `scripts/web-test-setup.sh` (npm ci of the pinned playwright-core); without them it is
# registered anyway and reports itself skipped (exit 77) with what to install. The real photos of
# ../shared are used when it is there (those checks are reported skipped otherwise).
if(CAMRULER_BUILD_TESTS)
  enable_testing()
  find_program(CAMRULER_NODE node)
  find_program(CAMRULER_CHROMIUM NAMES chromium chromium-browser)
  set(web_test_dir ${PROJECT_SOURCE_DIR}/web-tests)
  # The page's own words for the server's codes and notes: node only, no browser.
  if(CAMRULER_NODE)
    add_test(NAME camruler_web_page_words COMMAND ${CAMRULER_NODE} ${web_test_dir}/page_words.test.mjs)
  endif()
  if(CAMRULER_NODE AND CAMRULER_CHROMIUM)
    add_test(NAME camruler_web_app_browser
             COMMAND ${CAMRULER_NODE} ${web_test_dir}/web_app.test.mjs
                     --camruler $<TARGET_FILE:camruler> --chromium ${CAMRULER_CHROMIUM}
                     --out ${PROJECT_BINARY_DIR}/test-output/web
                     --shared ${PROJECT_SOURCE_DIR}/../shared
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  else()
    message(STATUS "camruler web app browser test: node or chromium not found, the test will "
                   "report itself skipped (install them with scripts/setup.sh and run "
                   "scripts/web-test-setup.sh)")
    add_test(NAME camruler_web_app_browser
             COMMAND sh -c "echo 'skipped: the browser test needs node and chromium (scripts/setup.sh, then scripts/web-test-setup.sh)'; exit 77")
  endif()
  # Two screens and some thirty measurements: room for a machine busy with the other tests.
  set_tests_properties(camruler_web_app_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
