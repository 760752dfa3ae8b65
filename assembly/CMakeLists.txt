# assembly/: scenario → model parameters. The builders that read a config::Scenario and return validated value-type
# parameters for the physics, simulation, teleop and session modules, with the values they derived from `auto`.
file(GLOB assembly_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
nanoteleop_add_library(assembly
  SOURCES ${assembly_sources}
  PUBLIC_LIBS nanoteleop::config nanoteleop::session nanoteleop::contact nanoteleop::simulation nanoteleop::teleop
              nanoteleop::actuators nanoteleop::common
  PRIVATE_LIBS nanoteleop::nanophysics)
