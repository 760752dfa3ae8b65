# assembly/: scenario → model parameters. The builders that read a config::Scenario and return validated value-type
# parameters for the physics, simulation, teleop and session modules, with the values they derived from `auto`.
file(GLOB assembly_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
nanoteleop_add_library(assembly
  SOURCES ${assembly_sources}
  PUBLIC_LIBS nanoteleop::config nanoteleop::session nanoteleop::contact nanoteleop::simulation nanoteleop::teleop
              nanoteleop::devices
              nanoteleop::actuators nanoteleop::common
  PRIVATE_LIBS nanoteleop::nanophysics)

# Benchmark (not a ctest): one teleoperation tick as a run builds it, every controller, link emulator and passivity
# controller on (docs/performance.md).
if(NANOTELEOP_BUILD_TESTS)
  add_executable(teleoperation_tick_benchmarks benchmarks/teleoperation_tick_benchmark.cc)
  target_include_directories(teleoperation_tick_benchmarks PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(teleoperation_tick_benchmarks PRIVATE nanoteleop::assembly benchmark::benchmark)
  nanoteleop_set_warnings(teleoperation_tick_benchmarks)
endif()
