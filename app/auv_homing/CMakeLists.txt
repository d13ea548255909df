# auv-homing: the homing service (app/auv_homing). ssl_homing_service holds everything but
# main() so the integration tests can link it.
find_package(Threads REQUIRED)
# ssl::node_services: the DroneCAN services our node answers (a library of its own: the
# services fuzzer links it without the rest of the service).
add_library(ssl_node_services node_services.cpp node_identity.cpp)
add_library(ssl::node_services ALIAS ssl_node_services)
target_include_directories(ssl_node_services PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ssl_node_services PUBLIC ssl::dronecan ssl::control ssl::rt ssl::config
  PRIVATE ssl::warnings)

add_library(ssl_homing_service
  homing_service.cpp
  liveness_monitor.cpp
  service_params.cpp
  service_runner.cpp
  sim_params.cpp
  telemetry_row.cpp
)
add_library(ssl::homing_service ALIAS ssl_homing_service)
target_include_directories(ssl_homing_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# ServiceParams holds the configuration's sections (ssl::service_config's types).
target_link_libraries(ssl_homing_service
  PUBLIC ssl::node_services ssl::detect ssl::geometry ssl::tracking ssl::control ssl::rt ssl::hal
    ssl::vehicle ssl::sim_hal ssl::sim
    ssl::os_support ssl::service_config ssl::telemetry
  PRIVATE ssl::config Threads::Threads ssl::warnings)

# The program, one file per start-up step (main.cpp lists them in order).
add_executable(auv-homing
  main.cpp
  command_line.cpp
  startup.cpp
  sim_hal_assembly.cpp
  replay_hal_assembly.cpp
  linux_hal_assembly.cpp
  attach_recording.cpp
  run_mode.cpp
  console_report.cpp
)
target_link_libraries(auv-homing PRIVATE ssl::homing_service ssl::service_config ssl::telemetry
  ssl::os_support ssl::v4l2 ssl::socketcan ssl::gpiod ssl::hal_mock ssl::sim_io ssl::recording
  ssl::cli Threads::Threads
  ssl::warnings)
# The default configuration: the simulator's, in the source tree (the installed unit passes
# --config /etc/auv-homing/auv-homing.yaml).
# The commit the build was configured from, for DroneCAN GetNodeInfo (empty outside a git
# checkout, e.g. a source package).
find_package(Git QUIET)
set(SSL_VCS_COMMIT "")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    OUTPUT_VARIABLE SSL_VCS_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
target_compile_definitions(auv-homing PRIVATE SSL_VERSION="${PROJECT_VERSION}"
  SSL_VCS_COMMIT="${SSL_VCS_COMMIT}"
  SSL_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/auv-homing.yaml")
# /usr/bin/auv-homing in the .deb (the unit's ExecStart); component runtime (packaging/).
install(TARGETS auv-homing RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

# app/auv_homing: the homing service. Its support libraries:
#   ssl::telemetry  - TelemetryRecord and its CSV writer (scripts/plot-telemetry.py plots it)
#   ssl::os_support - Linux process set-up: thread policies, mlockall, systemd notifications,
#                     the threads' futex wake-ups, the vision thread's helper pool
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

add_library(ssl_telemetry telemetry.cpp)
add_library(ssl::telemetry ALIAS ssl_telemetry)
target_include_directories(ssl_telemetry PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(ssl_telemetry PUBLIC ssl::control ssl::rt ssl::base
  PRIVATE ssl::driver_support ssl::warnings)

add_library(ssl_os_support rt_setup.cpp systemd_notify.cpp wakeup.cpp helper_pool.cpp)
add_library(ssl::os_support ALIAS ssl_os_support)
target_include_directories(ssl_os_support PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(ssl_os_support PUBLIC ssl::base ssl::detect
  PRIVATE ssl::driver_support PkgConfig::LIBSYSTEMD ssl::warnings)
