# apps/: the `nanoteleop` command-line program: argument parsing, printing, exit codes. Its commands form the
# library nanoteleop_cli, linked only by the program, its tests (tests/apps) and its benchmark; no module links it
# (tests/architecture/check_dependency_rules.sh).
add_library(nanoteleop_cli STATIC keys_command.cc materials_command.cc forces_command.cc forces_table.cc
            force_curve_command.cc analyze_command.cc run_command.cc replay_command.cc sweep_command.cc
            identify_command.cc identify_scenario.cc inspect_command.cc fit_result_json.cc scenario_fit_arguments.cc plotting.cc
            progress_bar.cc help_style.cc distributed_commands.cc view_command.cc session_command.cc
            session_devices.cc)
target_include_directories(nanoteleop_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nanoteleop_cli PUBLIC nanoteleop::assembly nanoteleop::identification CLI11::CLI11
                      PRIVATE nanoteleop::teleop nanoteleop::runner nanoteleop::calibration nanoteleop::distributed
                      nanoteleop::liveview nanoteleop::live nanoteleop::devices nanoteleop::teleop_dds
                      nlohmann_json::nlohmann_json)
target_compile_definitions(nanoteleop_cli PRIVATE NANOTELEOP_VERSION="${PROJECT_VERSION}"
                           NANOTELEOP_PLOT_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts/plots")
nanoteleop_set_warnings(nanoteleop_cli)
add_library(nanoteleop::cli ALIAS nanoteleop_cli)

add_executable(nanoteleop main.cc)
target_link_libraries(nanoteleop PRIVATE nanoteleop::cli CLI11::CLI11)
target_compile_definitions(nanoteleop PRIVATE NANOTELEOP_VERSION="${PROJECT_VERSION}")
nanoteleop_set_warnings(nanoteleop)

# Benchmark (not ctest): identify batch throughput over --jobs.
if(NANOTELEOP_BUILD_TESTS)
  add_executable(identify_batch_benchmarks benchmarks/identify_batch_benchmark.cc)
  target_link_libraries(identify_batch_benchmarks PRIVATE nanoteleop::identification benchmark::benchmark)
  target_compile_definitions(identify_batch_benchmarks PRIVATE NANOTELEOP_AFM_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/afm")
  nanoteleop_set_warnings(identify_batch_benchmarks)
endif()
