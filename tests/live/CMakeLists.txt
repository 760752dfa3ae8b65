file(GLOB live_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
nanoteleop_add_test(nanoteleop_live_tests SOURCES ${live_test_sources} LIBS nanoteleop::live)
