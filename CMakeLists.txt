cmake_minimum_required(VERSION 3.22)
# Debug keeps assertions and full debug info but optimises lightly (-Og, GCC's debugging level): Eigen's fixed-size
# code at -O0 made the Debug test suite about 12× slower than Release (662 s against 54 s on 2 cores).
set(CMAKE_CXX_FLAGS_DEBUG_INIT "-Og -g")
set(CMAKE_C_FLAGS_DEBUG_INIT "-Og -g")
# C is required: idlc_generate() injects generated .c files into the DDS transport target.
project(nanoteleop VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NANOTELEOP_BUILD_TESTS "Build the test suite" ON)
option(NANOTELEOP_WARNINGS_AS_ERRORS "Treat warnings in nanoteleop code as errors" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(NanoteleopDependencies)
include(NanoteleopHelpers)

# Modules in dependency order (see docs/architecture.md; tests/dependency_rules_test enforces it).
foreach(module common nanophysics contact actuators scaling teleop simulation devices session teleop_dds identification config assembly runner calibration distributed live liveview apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

if(NANOTELEOP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
