# One test directory per module, mirroring the source tree.
foreach(module architecture common nanophysics contact actuators scaling teleop simulation devices session teleop_dds identification config assembly runner calibration distributed live liveview apps docs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
