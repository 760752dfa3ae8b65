# The browser view's C++ tests (label liveview): the server over loopback HTTP and WebSocket (CivetWeb's client
# API), the messages, the run-directory reader.
file(GLOB liveview_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
nanoteleop_add_test(nanoteleop_liveview_tests SOURCES ${liveview_test_sources}
  LIBS nanoteleop::liveview nanoteleop::runner civetweb::civetweb nlohmann_json::nlohmann_json
  LABELS liveview)

# The browser test (browser_view_test.js): headless Chromium over the DevTools protocol against browser_fixture.
# Skipped (exit 77, saying why) without chromium or puppeteer-core; alone, since it measures the page's frame rate.
add_executable(liveview_browser_fixture browser_fixture.cc)
target_link_libraries(liveview_browser_fixture PRIVATE nanoteleop::liveview)
nanoteleop_set_warnings(liveview_browser_fixture)
find_program(NANOTELEOP_NODE node)
if(NANOTELEOP_NODE)
  add_test(NAME liveview.browser_view
           COMMAND ${NANOTELEOP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_view_test.js
                   $<TARGET_FILE:liveview_browser_fixture> ${CMAKE_CURRENT_BINARY_DIR}/artefacts)
else()
  add_test(NAME liveview.browser_view
           COMMAND sh -c "echo 'skipped: node is not installed (bash scripts/install-deps.sh installs npm and node)'; exit 77")
endif()
set_tests_properties(liveview.browser_view PROPERTIES SKIP_RETURN_CODE 77 LABELS liveview RUN_SERIAL TRUE TIMEOUT 120)
