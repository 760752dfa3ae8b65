# runner/: scripted experiments from scenario files (nanoteleop run / sweep / replay, docs/run.md).
# The git revision is taken once at configure time ("unknown" outside a git checkout).
execute_process(COMMAND git describe --always --dirty
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE NANOTELEOP_GIT_REVISION
                OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET
                RESULT_VARIABLE nanoteleop_git_result)
if(NOT nanoteleop_git_result EQUAL 0 OR NANOTELEOP_GIT_REVISION STREQUAL "")
  set(NANOTELEOP_GIT_REVISION "unknown")
endif()
file(GLOB runner_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
nanoteleop_add_library(runner
  SOURCES ${runner_sources}
  PUBLIC_LIBS nanoteleop::config nanoteleop::assembly nanoteleop::simulation nanoteleop::common
  PRIVATE_LIBS nanoteleop::actuators nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(nanoteleop_runner PRIVATE NANOTELEOP_VERSION="${PROJECT_VERSION}"
                           NANOTELEOP_GIT_REVISION="${NANOTELEOP_GIT_REVISION}")
target_link_libraries(nanoteleop_runner PRIVATE nanoteleop::session)
