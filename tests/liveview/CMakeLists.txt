# The browser view's C++ tests (label liveview): the server over loopback HTTP and WebSocket (CivetWeb's client
# API), the messages, the run-directory reader.
file(GLOB liveview_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
nanoteleop_add_test(nanoteleop_liveview_tests SOURCES ${liveview_test_sources}
  LIBS nanoteleop::liveview nanoteleop::runner civetweb::civetweb nlohmann_json::nlohmann_json
  LABELS liveview)
