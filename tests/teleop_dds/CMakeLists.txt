# Every test runs without CYCLONEDDS_URI, so its endpoints use the embedded loopback-only configuration and never
# leave the host (EndpointTest.UsesTheEmbeddedLoopbackConfiguration fails otherwise).
file(GLOB teleop_dds_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(source ${teleop_dds_tests})
  get_filename_component(name ${source} NAME_WE)
  nanoteleop_add_test(teleop_dds_${name} SOURCES ${source}
    LIBS nanoteleop::teleop_dds nanoteleop_teleop_dds_wire
    LABELS dds
    PROPERTIES ENVIRONMENT_MODIFICATION "CYCLONEDDS_URI=unset:")
endforeach()

# The ROS 2 peers: plain Cyclone programs with their own copy of the ROS 2 types (idl/ros2_wire.idl), linked with
# nothing of nanoteleop, each run by its test as a separate process whose path the test gets in `define`.
idlc_generate(TARGET teleop_dds_test_ros2_wire_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros2_wire.idl
              WARNINGS no-implicit-extensibility)
function(teleop_dds_add_ros2_peer peer source test define)
  add_executable(${peer} ${source})
  target_link_libraries(${peer} PRIVATE teleop_dds_test_ros2_wire_idl CycloneDDS::ddsc)
  target_include_directories(${peer} PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
  nanoteleop_set_warnings(${peer})
  target_compile_definitions(${test} PRIVATE ${define}="$<TARGET_FILE:${peer}>")
  add_dependencies(${test} ${peer})
endfunction()
# The wire test's reader and pose writer; the ros2 device test's fake haptic-device driver.
teleop_dds_add_ros2_peer(teleop_dds_ros2_wire_peer ros2_wire_peer.cc teleop_dds_ros2_wire_test NANOTELEOP_ROS2_WIRE_PEER)
teleop_dds_add_ros2_peer(teleop_dds_ros2_fake_driver ros2_fake_driver.cc teleop_dds_ros2_device_test
                         NANOTELEOP_ROS2_FAKE_DRIVER)
