# identification/: AFM data readers, preprocessing and Ceres fits. The only module linking Ceres (and libzip);
# nlohmann-json (header-only) reads the JSON metadata of afmformats .tab files.
file(GLOB identification_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LIBZIP QUIET IMPORTED_TARGET libzip)
endif()
if(NOT LIBZIP_FOUND)
  message(FATAL_ERROR "nanoteleop: required dependency libzip not found.\n"
                      "Install the Debian package 'libzip-dev' (bash scripts/install-deps.sh installs every missing one).")
endif()
nanoteleop_add_library(identification
  SOURCES ${identification_sources}
  PUBLIC_LIBS nanoteleop::simulation nanoteleop::contact nanoteleop::nanophysics nanoteleop::actuators
              nanoteleop::common Ceres::ceres
  PRIVATE_LIBS PkgConfig::LIBZIP nlohmann_json::nlohmann_json)

# Benchmarks (not ctest): the Hertz fit and the read → preprocess → contact point → fit pipeline.
if(NANOTELEOP_BUILD_TESTS AND TARGET nanoteleop_identification)
  add_executable(identification_benchmarks benchmarks/fit_benchmark.cc)
  target_link_libraries(identification_benchmarks PRIVATE nanoteleop::identification benchmark::benchmark)
  target_compile_definitions(identification_benchmarks PRIVATE
    NANOTELEOP_AFM_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/afm")
  nanoteleop_set_warnings(identification_benchmarks)
endif()
