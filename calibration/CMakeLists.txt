# calibration/: the `scenario` model of `nanoteleop identify` — scenario keys fitted to logged data by
# simulating through runner/ (Ceres, finite differences). Above runner/ and identification/; only apps/ uses it.
file(GLOB calibration_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
nanoteleop_add_library(calibration
  SOURCES ${calibration_sources}
  PUBLIC_LIBS nanoteleop::config nanoteleop::identification nanoteleop::common
  PRIVATE_LIBS nanoteleop::runner Ceres::ceres)

# The Monte-Carlo study of the scenario fit (docs/identify.md "scenario"); not a test, rerun by hand.
add_executable(scenario_fit_monte_carlo monte_carlo/scenario_fit_monte_carlo_main.cc)
target_link_libraries(scenario_fit_monte_carlo PRIVATE nanoteleop::calibration)
nanoteleop_set_warnings(scenario_fit_monte_carlo)
