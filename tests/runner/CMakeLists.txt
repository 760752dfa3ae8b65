nanoteleop_add_test(runner_scenario_keys_test SOURCES scenario_keys_test.cc
                    LIBS nanoteleop::runner nanoteleop::config LABELS runner)
nanoteleop_add_test(runner_test SOURCES runner_test.cc LIBS nanoteleop::runner LABELS runner)
nanoteleop_add_test(runner_experiment_kinds_test SOURCES experiment_kinds_test.cc
                    LIBS nanoteleop::runner nanoteleop::config LABELS runner)
nanoteleop_add_test(runner_experiments_test SOURCES experiments_test.cc LIBS nanoteleop::runner LABELS runner)
nanoteleop_add_test(runner_particle_pushing_test SOURCES particle_pushing_test.cc
                    LIBS nanoteleop::runner nanoteleop::contact LABELS runner)
nanoteleop_add_test(runner_stability_map_test SOURCES stability_map_test.cc LIBS nanoteleop::runner LABELS runner)
nanoteleop_add_test(runner_delay_robustness_test SOURCES delay_robustness_test.cc LIBS nanoteleop::runner
                    nanoteleop::config LABELS runner)
nanoteleop_add_test(runner_piezo_tracking_test SOURCES piezo_tracking_test.cc LIBS nanoteleop::runner LABELS runner)
nanoteleop_add_test(runner_run_log_test SOURCES run_log_test.cc LIBS nanoteleop::runner LABELS runner)
nanoteleop_add_test(runner_session_link_test SOURCES session_link_test.cc LIBS nanoteleop::runner nanoteleop::config
                    LABELS runner)
nanoteleop_add_test(runner_operator_input_test SOURCES operator_input_test.cc LIBS nanoteleop::runner nanoteleop::config
                    LABELS runner)
nanoteleop_add_test(runner_teleoperation_log_test SOURCES teleoperation_log_test.cc
                    LIBS nanoteleop::runner nanoteleop::session nanoteleop::config LABELS runner)
