# live/: the live session (docs/live.md) — the real-time haptic loop around an in-process session or a remote
# slave, the device it drives, the frame it publishes to the dashboard and the browser view, and its recording.
file(GLOB live_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
nanoteleop_add_library(live
  SOURCES ${live_sources}
  PUBLIC_LIBS nanoteleop::runner nanoteleop::assembly nanoteleop::config nanoteleop::session nanoteleop::teleop
              nanoteleop::common)
