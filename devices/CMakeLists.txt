# devices/: live input devices behind teleop::HapticDriver that need no other library (the Linux input device).
# Depends on teleop/, scaling/ and common/ only.
file(GLOB devices_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
nanoteleop_add_library(devices SOURCES ${devices_sources} PUBLIC_LIBS nanoteleop::teleop nanoteleop::scaling
                       nanoteleop::common)
