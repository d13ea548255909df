# app/auv_homing: the homing service. Its support libraries:
#   ssl::telemetry  - TelemetryRecord and its CSV writer (scripts/plot-telemetry.py plots it)
#   ssl::os_support - Linux process set-up: thread policies, mlockall, systemd notifications
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

add_library(ssl_telemetry telemetry.cpp)
add_library(ssl::telemetry ALIAS ssl_telemetry)
target_include_directories(ssl_telemetry PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(ssl_telemetry PUBLIC ssl::control ssl::rt ssl::base
  PRIVATE ssl::driver_support ssl::warnings)

add_library(ssl_os_support rt_setup.cpp systemd_notify.cpp)
add_library(ssl::os_support ALIAS ssl_os_support)
target_include_directories(ssl_os_support PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(ssl_os_support PUBLIC ssl::base
  PRIVATE ssl::driver_support PkgConfig::LIBSYSTEMD ssl::warnings)
