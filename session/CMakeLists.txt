# session/: the in-process closed loop — operator, master device, controller, transport seam and slave plant.
file(GLOB session_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
nanoteleop_add_library(session
  SOURCES ${session_sources}
  PUBLIC_LIBS nanoteleop::teleop nanoteleop::simulation nanoteleop::contact nanoteleop::scaling nanoteleop::actuators
              nanoteleop::common)

# Benchmark (not a ctest): one closed-loop tick (operator, device, controller, quasi-static slave).
if(NANOTELEOP_BUILD_TESTS)
  add_executable(session_benchmarks benchmarks/session_benchmark.cc)
  target_include_directories(session_benchmarks PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(session_benchmarks PRIVATE nanoteleop::session benchmark::benchmark)
  nanoteleop_set_warnings(session_benchmarks)
endif()
