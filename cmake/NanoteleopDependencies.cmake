# Every dependency is a Debian package; `scripts/install-deps.sh` installs the missing ones.
# A missing package stops configuration with a message naming the Debian package to install.

include(NanoteleopRequirePackage)

nanoteleop_require_package(Eigen3 libeigen3-dev 3.4 NO_MODULE)
nanoteleop_require_package(SUNDIALS libsundials-dev 6.4 COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
nanoteleop_require_package(Ceres libceres-dev 2.1)
nanoteleop_require_package(CycloneDDS cyclonedds-dev 0.10)
find_program(NANOTELEOP_IDLC idlc)
if(NOT NANOTELEOP_IDLC)
  message(FATAL_ERROR
    "nanoteleop: required tool idlc (Cyclone DDS IDL compiler) not found.\n"
    "Install the Debian package 'cyclonedds-tools' (bash scripts/install-deps.sh installs every missing one).")
endif()
nanoteleop_require_package(GTest libgtest-dev)
nanoteleop_require_package(benchmark libbenchmark-dev)
nanoteleop_require_package(CLI11 libcli11-dev)
nanoteleop_require_package(yaml-cpp libyaml-cpp-dev)
nanoteleop_require_package(nlohmann_json nlohmann-json3-dev)
# The browser view (liveview/): CivetWeb serves the page and its WebSocket; three.js (Debian's libjs-three, r111) is
# served from its installed directory at run time, never fetched from the internet.
# Found by header and library: Debian's civetweb-config.cmake names the civetweb program of another package
# (/usr/bin/civetweb) and fails without it.
find_path(NANOTELEOP_CIVETWEB_INCLUDE_DIR civetweb.h)
find_library(NANOTELEOP_CIVETWEB_LIBRARY civetweb)
if(NOT NANOTELEOP_CIVETWEB_INCLUDE_DIR OR NOT NANOTELEOP_CIVETWEB_LIBRARY)
  message(FATAL_ERROR
    "nanoteleop: required dependency CivetWeb (civetweb.h, libcivetweb) not found.\n"
    "Install the Debian package 'libcivetweb-dev' (bash scripts/install-deps.sh installs every missing one).")
endif()
add_library(civetweb::civetweb UNKNOWN IMPORTED)
set_target_properties(civetweb::civetweb PROPERTIES
  IMPORTED_LOCATION ${NANOTELEOP_CIVETWEB_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${NANOTELEOP_CIVETWEB_INCLUDE_DIR})
set(NANOTELEOP_THREE_JS_DIR /usr/share/javascript/three CACHE PATH "Directory of three.min.js (Debian libjs-three)")
if(NOT EXISTS ${NANOTELEOP_THREE_JS_DIR}/three.min.js)
  message(FATAL_ERROR
    "nanoteleop: three.js not found at ${NANOTELEOP_THREE_JS_DIR}/three.min.js (the browser view serves it).\n"
    "Install the Debian package 'libjs-three' (bash scripts/install-deps.sh installs every missing one).")
endif()
