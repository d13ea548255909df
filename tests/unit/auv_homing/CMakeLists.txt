find_package(Threads REQUIRED)
# tests/unit/auv_homing: the homing service's support libraries (telemetry, RT set-up, systemd).
ssl_add_test(ssl_rt_setup_test
  SOURCES rt_setup_test.cpp
  LIBS ssl::os_support
  LABELS unit)

ssl_add_test(ssl_systemd_notify_test
  SOURCES systemd_notify_test.cpp
  LIBS ssl::os_support
  LABELS unit)

ssl_add_test(ssl_telemetry_test
  SOURCES telemetry_test.cpp
  LIBS ssl::telemetry
  LABELS unit)

# Runs scripts/plot-telemetry.py as a user does (its #!/usr/bin/python3, the Debian interpreter
# that python3-matplotlib from install-deps.sh installs into) on a generated log.
ssl_add_test(ssl_plot_telemetry_test
  SOURCES plot_telemetry_test.cpp
  LIBS ssl::telemetry ssl::io
  LABELS unit)

# systemd-analyze (verify, security), systemd-sysusers and cmake --install on the deployment files.
ssl_add_test(ssl_systemd_unit_test
  SOURCES systemd_unit_test.cpp
  LIBS ssl::service_config
  LABELS unit)
target_compile_definitions(ssl_systemd_unit_test PRIVATE SSL_CMAKE_COMMAND="${CMAKE_COMMAND}")

# The vision thread's helper pool: every item once per job (label tsan: CI runs it under
# ThreadSanitizer).
ssl_add_test(ssl_helper_pool_test
  SOURCES helper_pool_test.cpp
  LIBS ssl::os_support Threads::Threads
  LABELS tsan)

# The threads' futex wake-ups: no notify lost.
ssl_add_test(ssl_wakeup_test
  SOURCES wakeup_test.cpp
  LIBS ssl::os_support ssl::rt Threads::Threads
  LABELS unit)

ssl_add_test(ssl_status_light_test
  SOURCES status_light_test.cpp
  LIBS ssl::homing_service ssl::hal_mock
  LABELS unit)

# The watchdog's liveness rule on hand-made heartbeat samples (no thread, time passed in).
ssl_add_test(ssl_liveness_monitor_test
  SOURCES liveness_monitor_test.cpp
  LIBS ssl::homing_service
  LABELS unit)

# ServiceParams from a loaded configuration (service_params.cpp).
ssl_add_test(ssl_service_params_test
  SOURCES service_params_test.cpp
  LIBS ssl::homing_service ssl::service_config
  LABELS unit)
# The DroneCAN node services (GetNodeInfo, RestartNode, param.GetSet/ExecuteOpcode) from a
# client's side, and the tuning file they save.
ssl_add_test(ssl_node_services_test
  SOURCES node_services_test.cpp tuning_file_test.cpp
  LIBS ssl::homing_service ssl::config ssl::hal_mock
  LABELS unit)
