# apps/: the `nanoteleop` command-line program. Thin: parses options, calls the modules, prints.
# The force-table builder is also a library so tests can check it without spawning the program.
add_library(nanoteleop_forces_table STATIC forces_table.cc slave_setup.cc identify_pipeline.cc architecture_models.cc)
target_include_directories(nanoteleop_forces_table PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nanoteleop_forces_table PUBLIC nanoteleop::config nanoteleop::nanophysics nanoteleop::contact
                      nanoteleop::simulation nanoteleop::identification nanoteleop::teleop)
nanoteleop_set_warnings(nanoteleop_forces_table)
add_library(nanoteleop::forces_table ALIAS nanoteleop_forces_table)

add_executable(nanoteleop main.cc keys_command.cc materials_command.cc forces_command.cc force_curve_command.cc analyze_command.cc
               run_command.cc replay_command.cc sweep_command.cc identify_command.cc identify_scenario.cc plotting.cc progress_bar.cc)
target_link_libraries(nanoteleop PRIVATE nanoteleop::forces_table nanoteleop::teleop nanoteleop::runner
                      nanoteleop::identification nanoteleop::calibration
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(nanoteleop PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(nanoteleop PRIVATE NANOTELEOP_VERSION="${PROJECT_VERSION}"
                           NANOTELEOP_PLOT_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts/plots")
nanoteleop_set_warnings(nanoteleop)


# Benchmark (not ctest): identify batch throughput over --jobs.
if(NANOTELEOP_BUILD_TESTS)
  add_executable(identify_batch_benchmarks benchmarks/identify_batch_benchmark.cc)
  target_link_libraries(identify_batch_benchmarks PRIVATE nanoteleop::forces_table benchmark::benchmark)
  target_include_directories(identify_batch_benchmarks PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(identify_batch_benchmarks PRIVATE NANOTELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  nanoteleop_set_warnings(identify_batch_benchmarks)
endif()
