nanoteleop_add_test(assembly_teleoperation_setup_test SOURCES teleoperation_setup_test.cc
                    LIBS nanoteleop::assembly nanoteleop::session nanoteleop::config LABELS assembly)
nanoteleop_add_test(assembly_pushing_setup_test SOURCES pushing_setup_test.cc
                    LIBS nanoteleop::assembly nanoteleop::config LABELS assembly)
nanoteleop_add_test(assembly_piezo_tracking_setup_test SOURCES piezo_tracking_setup_test.cc
                    LIBS nanoteleop::assembly nanoteleop::actuators nanoteleop::config LABELS assembly)
nanoteleop_add_test(assembly_stability_map_setup_test SOURCES stability_map_setup_test.cc
                    LIBS nanoteleop::assembly nanoteleop::config LABELS assembly)
nanoteleop_add_test(assembly_ros2_setup_test SOURCES ros2_setup_test.cc
                    LIBS nanoteleop::assembly nanoteleop::config LABELS assembly)
nanoteleop_add_test(assembly_distributed_setup_test SOURCES distributed_setup_test.cc
                    LIBS nanoteleop::assembly nanoteleop::config LABELS assembly)
nanoteleop_add_test(assembly_device_setup_test SOURCES device_setup_test.cc
                    LIBS nanoteleop::assembly nanoteleop::config LABELS assembly)
