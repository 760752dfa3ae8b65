nanoteleop_add_test(apps_forces_table_test SOURCES forces_table_test.cc LIBS nanoteleop::cli LABELS apps)
nanoteleop_add_test(apps_scenario_fit_arguments_test SOURCES scenario_fit_arguments_test.cc LIBS nanoteleop::cli
                    LABELS apps)
nanoteleop_add_test(apps_fit_result_json_test SOURCES fit_result_json_test.cc
                    LIBS nanoteleop::cli nlohmann_json::nlohmann_json LABELS apps)
nanoteleop_add_test(apps_cli_test SOURCES cli_test.cc LIBS nanoteleop::common nanoteleop::contact LABELS apps)
target_compile_definitions(apps_cli_test PRIVATE NANOTELEOP_CLI="$<TARGET_FILE:nanoteleop>")
add_dependencies(apps_cli_test nanoteleop)
nanoteleop_add_test(apps_shipped_scenarios_test SOURCES shipped_scenarios_test.cc LIBS nanoteleop::cli LABELS apps)
nanoteleop_add_test(apps_identify_cli_test SOURCES identify_cli_test.cc LIBS nanoteleop::actuators LABELS apps)
target_compile_definitions(apps_identify_cli_test PRIVATE NANOTELEOP_CLI="$<TARGET_FILE:nanoteleop>")
add_dependencies(apps_identify_cli_test nanoteleop)
nanoteleop_add_test(apps_identify_scenario_cli_test SOURCES identify_scenario_cli_test.cc
                    LIBS nanoteleop::common nlohmann_json::nlohmann_json LABELS apps)
target_compile_definitions(apps_identify_scenario_cli_test PRIVATE NANOTELEOP_CLI="$<TARGET_FILE:nanoteleop>")
add_dependencies(apps_identify_scenario_cli_test nanoteleop)
nanoteleop_add_test(apps_identify_creep_cli_test SOURCES identify_creep_cli_test.cc LIBS nanoteleop::actuators LABELS apps)
target_compile_definitions(apps_identify_creep_cli_test PRIVATE NANOTELEOP_CLI="$<TARGET_FILE:nanoteleop>")
add_dependencies(apps_identify_creep_cli_test nanoteleop)
nanoteleop_add_test(apps_identify_piezo_loop_test SOURCES identify_piezo_loop_test.cc
                    LIBS nanoteleop::actuators nlohmann_json::nlohmann_json LABELS apps)
target_compile_definitions(apps_identify_piezo_loop_test PRIVATE NANOTELEOP_CLI="$<TARGET_FILE:nanoteleop>")
add_dependencies(apps_identify_piezo_loop_test nanoteleop)
nanoteleop_add_test(apps_identify_vdw_test SOURCES identify_vdw_test.cc
                    LIBS nanoteleop::identification nlohmann_json::nlohmann_json LABELS apps)
target_compile_definitions(apps_identify_vdw_test PRIVATE NANOTELEOP_CLI="$<TARGET_FILE:nanoteleop>")
add_dependencies(apps_identify_vdw_test nanoteleop)
# The live session's dashboard driven through tmux (docs/live.md "Dashboard"); skipped (77) without tmux.
add_test(NAME apps.session_tmux COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/session_tmux_test.sh $<TARGET_FILE:nanoteleop>)
set_tests_properties(apps.session_tmux PROPERTIES LABELS apps TIMEOUT 90 SKIP_RETURN_CODE 77)
# The --device branches of apps/session_devices.cc; the ros2 one opens a DDS participant.
nanoteleop_add_test(apps_session_devices_test SOURCES session_devices_test.cc LIBS nanoteleop::cli LABELS apps dds
                    PROPERTIES ENVIRONMENT_MODIFICATION "CYCLONEDDS_URI=unset:")
